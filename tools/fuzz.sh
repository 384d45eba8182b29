#!/usr/bin/env bash
# Fuzz every reader of user files (tests/fuzz/: libFuzzer + ASan + UBSan, built with Debian's clang in
# build/fuzz), each for SECONDS (default 60), from seed corpora our writers make plus Debian's AAL table.
# Prints one line per target: executions, corpus size, and whether it found a crash, a leak, a timeout
# or a sanitizer report (the reproducer is kept in build/fuzz/findings/TARGET/).  Exits non-zero if any
# target found something or could not run.
#
# BF_FUZZ_RUNS=N instead runs each target for N inputs from a fixed seed and a fresh corpus: the same
# inputs every time (CI's smoke run: a new finding shows up in an exploratory run, not as a random CI failure).
#
# usage: tools/fuzz.sh [SECONDS] [TARGET...]
set -uo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
seconds=${1:-60}
shift || true
build=build/fuzz
targets=("$@")
((${#targets[@]})) || targets=(contour_stack json grid_json points_json label_table anatomy_json ply obj gifti nifti points_csv macro_element_set model swc ntscable)

if ! command -v clang++ > /dev/null; then
  echo "fuzz.sh: clang++ not found (tools/install_deps.sh installs Debian's clang)" >&2
  exit 1
fi
cmake -S . -B "$build" -DBF_FUZZ=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ > "$build.configure.log" 2>&1 ||
  { cat "$build.configure.log" >&2; echo "fuzz.sh: configure failed" >&2; exit 1; }
cmake --build "$build" -j"$(nproc)" --target fuzz_seeds "${targets[@]/#/fuzz_}" 2>&1 | tail -3
((PIPESTATUS[0] == 0)) || { echo "fuzz.sh: build failed" >&2; exit 1; }

seeds=$build/seeds
rm -rf "$seeds"
"$build/tests/fuzz/fuzz_seeds" "$seeds" || { echo "fuzz.sh: writing the seeds failed" >&2; exit 1; }
[[ -f /usr/share/mricron/templates/aal.nii.txt ]] && cp /usr/share/mricron/templates/aal.nii.txt "$seeds/label_table/"
[[ -f /usr/share/nrn/demo/pyramid.nrn ]] && cp /usr/share/nrn/demo/pyramid.nrn "$seeds/ntscable/"

failed=0
printf '%-14s %12s %8s %9s  %s\n' target executions exec/s corpus result
for t in "${targets[@]}"; do
  corpus=$build/corpus/$t
  budget=(-max_total_time="$seconds")
  if [[ -n ${BF_FUZZ_RUNS:-} ]]; then
    corpus=$build/smoke-corpus/$t
    rm -rf "$corpus"
    budget=(-runs="$BF_FUZZ_RUNS" -seed=1)
  fi
  findings=$build/findings/$t
  mkdir -p "$corpus" "$findings"
  log=$build/$t.log
  # -rss_limit_mb / -malloc_limit_mb: a header that claims gigabytes must be refused, not allocated.
  "$build/tests/fuzz/fuzz_$t" "$corpus" "$seeds/$t" "${budget[@]}" -timeout=10 -rss_limit_mb=2048 \
    -malloc_limit_mb=1024 -max_len=65536 -print_final_stats=1 -artifact_prefix="$findings/" > "$log" 2>&1
  rc=$?
  execs=$(grep -E '^stat::number_of_executed_units:' "$log" | awk '{print $2}')
  rate=$(grep -E '^stat::average_exec_per_sec:' "$log" | awk '{print $2}')
  size=$(find "$corpus" -type f | wc -l)
  result=ok
  if ((rc != 0)); then
    failed=1
    result="FOUND (exit $rc): $(grep -m1 -E 'ERROR: (libFuzzer|AddressSanitizer|LeakSanitizer)|runtime error|Test unit written' "$log" | cut -c1-120) (log $log)"
  fi
  printf '%-14s %12s %8s %9s  %s\n' "$t" "${execs:-0}" "${rate:-0}" "$size" "$result"
done
exit $failed

#!/usr/bin/env bash
# All of BrainForest's tests, from a fresh machine: install what is missing, build native + WASM
# (incrementally), then run the layers and print one summary line per layer:
#   native      GoogleTest through `ctest --preset native`
#   wasm        node --test tests/wasm/     (the WASM core under Node, compared with the native CLI)
#   browser     node --test tests/browser/  (the viewer in headless Chromium, also on the output of
#               `brainforest build --out build/test-out`, and serve.mjs)
#   sanitizers  the same GoogleTest suite built by the native-debug preset (ASan + UBSan at -O1), but the
#               full Colin27 build; a sanitizer report fails its test
#   fuzz        tools/fuzz.sh: every reader of user files under libFuzzer, BF_FUZZ_RUNS inputs each (default
#               200000, from a fixed seed: the same inputs every run)
#   faults      tests/faults/kill_build.py: `brainforest build` killed by SIGKILL BF_KILLS times (default 1; the
#               issue's 10 by hand: each costs a build and a half) at random moments, out/ checked file by
#               file, then run to completion and compared byte for byte with the pipeline run above
# BF_LAYERS (e.g. "native wasm browser") runs some of them.
# Exits non-zero if anything failed, or if a layer could not run.
set -uo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

logs=build/test-logs
failed=0
declare -A passed_of failed_of skipped_of note_of
layers=(native wasm browser sanitizers fuzz faults)
read -r -a wanted <<< "${BF_LAYERS:-${layers[*]}}"
want() { [[ " ${wanted[*]} " == *" $1 "* ]]; }

step() { echo; echo "=== $* ==="; }

if ! tools/install_deps.sh; then
  echo "test.sh: installing dependencies failed" >&2
  exit 1
fi
mkdir -p "$logs"

step "build native"
native_built=1
tools/build.sh native || native_built=0
step "build wasm"
wasm_built=1
tools/build.sh wasm || wasm_built=0
debug_built=0
if want sanitizers; then
  step "build native-debug (ASan + UBSan)"
  debug_built=1
  tools/build.sh native-debug || debug_built=0
fi

# run LAYER LOGFILE COMMAND...: run, tee the output, and count passes, failures and skips from the
# runner's own closing lines (a skipped test is not a pass).
run_layer() {
  local layer=$1
  shift
  local log=$logs/$layer.log
  step "test $layer: $*"
  "$@" 2>&1 | tee "$log"
  local rc=${PIPESTATUS[0]}
  local p f s
  if [[ $layer == native || $layer == sanitizers ]]; then
    # "100% tests passed, 0 tests failed out of 42"
    local line
    line=$(grep -E '^[0-9]+% tests passed, [0-9]+ tests? failed out of [0-9]+' "$log" | tail -1)
    if [[ -n $line ]]; then
      f=$(sed -E 's/.* ([0-9]+) tests? failed out of ([0-9]+).*/\1/' <<< "$line")
      local total
      total=$(sed -E 's/.* failed out of ([0-9]+).*/\1/' <<< "$line")
      # ctest counts a skipped test (GTEST_SKIP) among the passed ones; it lists it as "(Skipped)".
      s=$(grep -cE '^[[:space:]]*[0-9]+ - .* \(Skipped\)$' "$log")
      p=$((total - f - s))
    fi
  elif [[ $layer == fuzz ]]; then
    # one line per target: "NAME EXECUTIONS EXEC/S CORPUS ok|FOUND ..."
    p=$(grep -cE '^[a-z_]+ +[0-9]+ +[0-9]+ +[0-9]+  ok$' "$log")
    f=$(grep -cE '^[a-z_]+ +[0-9]+ +[0-9]+ +[0-9]+  FOUND' "$log")
    s=0
  else
    p=$(grep -E '^# pass [0-9]+' "$log" | tail -1 | awk '{print $3}')
    f=$(grep -E '^# fail [0-9]+' "$log" | tail -1 | awk '{print $3}')
    local c
    c=$(grep -E '^# cancelled [0-9]+' "$log" | tail -1 | awk '{print $3}')
    f=$((${f:-0} + ${c:-0}))
    local sk td
    sk=$(grep -E '^# skipped [0-9]+' "$log" | tail -1 | awk '{print $3}')
    td=$(grep -E '^# todo [0-9]+' "$log" | tail -1 | awk '{print $3}')
    s=$((${sk:-0} + ${td:-0}))
  fi
  skipped_of[$layer]=${s:-0}
  passed_of[$layer]=${p:-0}
  failed_of[$layer]=${f:-0}
  if [[ $rc -ne 0 ]]; then
    failed=1
    # A runner that failed without counting a failed test (crash, no tests found) still fails.
    ((failed_of[$layer] > 0)) || failed_of[$layer]=1
    note_of[$layer]="(exit $rc)"
  elif ((passed_of[$layer] == 0)); then
    failed=1
    note_of[$layer]="(no test ran)"
  fi
}

skip_layer() {
  failed=1
  passed_of[$1]=0
  failed_of[$1]=1
  skipped_of[$1]=0
  note_of[$1]="(not run: $2)"
}

export NODE_PATH=/usr/share/nodejs${NODE_PATH:+:$NODE_PATH}
export BF_CLI=${BF_CLI:-$PWD/build/native/native/brainforest}

# The browser layer also opens what `brainforest build` writes (skipped when out/ is current).
export BF_BUILD_OUT=${BF_BUILD_OUT:-$PWD/build/test-out}
if ((native_built)) && [[ ! -f $BF_BUILD_OUT/report.json || $BF_CLI -nt $BF_BUILD_OUT/report.json ]]; then
  step "pipeline: brainforest build --out $BF_BUILD_OUT"
  start=$SECONDS
  "$BF_CLI" build --out "$BF_BUILD_OUT" || echo "test.sh: brainforest build failed; the browser layer will say so" >&2
  echo "test.sh: pipeline done in $((SECONDS - start)) s"
fi

if ((native_built)); then
  run_layer native ctest --preset native -j"$(nproc)"
else
  skip_layer native "native build failed"
fi
if ((wasm_built && native_built)); then
  run_layer wasm node --test tests/wasm/
else
  skip_layer wasm "$( ((wasm_built)) && echo "native build failed" || echo "wasm build failed")"
fi
if ((wasm_built)); then
  run_layer browser node --test --test-concurrency=1 tests/browser/
else
  skip_layer browser "wasm build failed"
fi
if want sanitizers; then
  if ((debug_built)); then
    run_layer sanitizers ctest --preset native-debug -j"$(nproc)"
  else
    skip_layer sanitizers "native-debug build failed"
  fi
fi
if want fuzz; then
  BF_FUZZ_RUNS=${BF_FUZZ_RUNS:-200000} run_layer fuzz tools/fuzz.sh
fi
if want faults; then
  if ((native_built)) && [[ -f $BF_BUILD_OUT/report.json ]]; then
    run_layer faults /usr/bin/python3 tests/faults/kill_build.py --brainforest "$BF_CLI" --reference "$BF_BUILD_OUT" \
      --kills "${BF_KILLS:-1}" --seed "${BF_KILL_SEED:-$RANDOM}" --work build/kill_test
  else
    skip_layer faults "no pipeline output to compare with"
  fi
fi

echo
echo "=== summary (logs in $logs/) ==="
total_p=0
total_f=0
total_s=0
ran=()
for layer in "${layers[@]}"; do [[ -n ${passed_of[$layer]:-} ]] && ran+=("$layer"); done
for layer in "${ran[@]}"; do
  [[ -z ${note_of[$layer]:-} ]] || echo "note, $layer layer ${note_of[$layer]}"
done
for layer in "${ran[@]}"; do
  printf '%s: %d passed, %d failed, %d skipped\n' "$layer" "${passed_of[$layer]}" "${failed_of[$layer]}" "${skipped_of[$layer]}"
  total_p=$((total_p + passed_of[$layer]))
  total_f=$((total_f + failed_of[$layer]))
  total_s=$((total_s + skipped_of[$layer]))
done
echo "total: $total_p passed, $total_f failed, $total_s skipped"
exit $failed

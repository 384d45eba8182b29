#!/usr/bin/env bash
# Format the sources: C++ with clang-format (the committed .clang-format), JS/HTML/CSS with the
# pinned prettier from node_modules (.prettierrc.json), CMake with cmake-format when installed.
#   tools/format.sh          rewrite files in place
#   tools/format.sh --check  change nothing; exit non-zero if something is not formatted
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

check=0
[[ ${1:-} == --check ]] && check=1
status=0

mapfile -t cpp < <(git ls-files '*.cpp' '*.h' '*.hpp')
if command -v clang-format > /dev/null; then
  if ((check)); then
    clang-format --dry-run --Werror "${cpp[@]}" || status=1
  else
    clang-format -i "${cpp[@]}"
  fi
  echo "format.sh: clang-format: ${#cpp[@]} C++ files"
else
  echo "format.sh: clang-format not installed (tools/install_deps.sh installs it); C++ skipped" >&2
  status=1
fi

mapfile -t js < <(git ls-files '*.js' '*.mjs' '*.cjs' '*.html' '*.css' | grep -v '^node_modules/')
if [[ -x node_modules/.bin/prettier ]]; then
  if ((check)); then
    node_modules/.bin/prettier --check "${js[@]}" || status=1
  else
    node_modules/.bin/prettier --write --log-level warn "${js[@]}"
  fi
  echo "format.sh: prettier: ${#js[@]} JS/HTML/CSS files"
else
  echo "format.sh: prettier missing from node_modules (npm ci); JS skipped" >&2
  status=1
fi

mapfile -t cmake < <(git ls-files 'CMakeLists.txt' '*/CMakeLists.txt' '*.cmake')
if command -v cmake-format > /dev/null; then
  if ((check)); then cmake-format --check "${cmake[@]}" || status=1; else cmake-format -i "${cmake[@]}"; fi
  echo "format.sh: cmake-format: ${#cmake[@]} CMake files"
else
  echo "format.sh: cmake-format not installed (optional); CMake files left as they are"
fi
exit $status

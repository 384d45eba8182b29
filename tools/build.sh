#!/usr/bin/env bash
# Build BrainForest through the CMake presets, incrementally:
#   native Release -> build/native (the `brainforest` program and the GoogleTest suite)
#   WebAssembly    -> build/wasm   (build/wasm/wasm/: the core for Node and for the web)
# Usage: tools/build.sh [native] [wasm]    (default: both)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

# Debian's em++ needs Node to see Debian's node modules (acorn): toolchain note 1.
export NODE_PATH=/usr/share/nodejs${NODE_PATH:+:$NODE_PATH}
jobs=${BF_JOBS:-$(nproc)}

targets=("$@")
((${#targets[@]})) || targets=(native wasm)

for preset in "${targets[@]}"; do
  case $preset in
    native | wasm | native-debug) ;;
    *) echo "build.sh: unknown target '$preset' (native, wasm, native-debug)" >&2; exit 2 ;;
  esac
  start=$SECONDS
  # Configure once; afterwards `cmake --build` re-runs configuration by itself when a CMakeLists.txt
  # or a globbed folder changes.
  if [[ ! -f build/$preset/CMakeCache.txt ]]; then
    echo "build.sh: configure $preset"
    cmake --preset "$preset" > /dev/null
  fi
  echo "build.sh: build $preset (-j$jobs)"
  cmake --build --preset "$preset" -j"$jobs"
  echo "build.sh: $preset done in $((SECONDS - start)) s"
done

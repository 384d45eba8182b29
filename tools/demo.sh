#!/usr/bin/env bash
# The demo, from a fresh machine: install what is missing, build, run the pipeline on the default
# data (Colin27 + AAL from Debian's mricron-data) into out/, and serve the viewer on loopback.
#   PORT=8080 (default) tools/demo.sh        FORCE=1 re-runs the pipeline even if out/ is current
# The pipeline is skipped when out/report.json is newer than the `brainforest` program.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

port=${PORT:-8080}
tools/install_deps.sh
tools/build.sh native wasm

# Where CMake put the program (native/CMakeLists.txt, target `brainforest`, preset build/native).
exe=build/native/native/brainforest
if [[ ! -x $exe ]]; then
  exe=$(find build/native -type f -name brainforest -perm -u+x -print -quit)
  [[ -n $exe ]] || { echo "demo.sh: the brainforest program was not built" >&2; exit 1; }
fi

if [[ ${FORCE:-0} == 1 || ! -f out/report.json || $exe -nt out/report.json ]]; then
  echo "demo.sh: $exe build"
  start=$SECONDS
  "$exe" build
  echo "demo.sh: pipeline done in $((SECONDS - start)) s"
else
  echo "demo.sh: out/ is up to date with $exe (FORCE=1 to run the pipeline again)"
fi
for f in out/contours/pial.json out/contours/white.json out/report.json; do
  [[ -f $f ]] || echo "demo.sh: WARNING: $f is missing; the viewer shows what there is" >&2
done

# The viewer opens out/pial.glb and out/white.glb (surfaces with their curvature) when present.
# `brainforest build` writes them; from a build that wrote only out/surfaces/NAME.ply they are made
# here by `brainforest curvature`, if this program writes glbs.
for name in pial white; do
  glb=out/$name.glb
  ply=out/surfaces/$name.ply
  if [[ ! -f $glb || ( -f $ply && $ply -nt $glb ) ]] && [[ -f $ply ]] && "$exe" curvature --help | grep -q '\.glb'; then
    echo "demo.sh: $exe curvature --mesh $ply --out $glb"
    "$exe" curvature --mesh "$ply" --name "$name" --out "$glb" --quiet > /dev/null ||
      echo "demo.sh: WARNING: could not make $glb" >&2
  fi
  [[ -f $glb ]] && echo "demo.sh: the viewer opens $glb" ||
    echo "demo.sh: no $glb (no reconstructed $name surface yet); the viewer shows the contours" >&2
done

echo "demo.sh: open http://127.0.0.1:$port/ (Ctrl-C stops the server)"
exec node tools/serve.mjs --port "$port"

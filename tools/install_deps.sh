#!/usr/bin/env bash
# Install what BrainForest needs on Debian 12, and nothing that is already there.
#
# Idempotent: each Debian package is checked with dpkg-query; `apt-get update`
# runs once, and only when something is missing.  Node.js and npm are taken
# from the machine when present (they may come from outside Debian); Debian's
# are installed only when `node` / `npm` are absent.  npm packages are
# installed with `npm ci` when node_modules is missing or older than
# package-lock.json.  Nothing else is downloaded: no browser (the tests use
# Debian's /usr/bin/chromium).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

export DEBIAN_FRONTEND=noninteractive

# Compilers, core libraries, WebAssembly, browser, default data, peers (neuron: the traced pyramidal cell
# /usr/share/nrn/demo/pyramid.nrn and python3-neuron, the peer of tools/nrn_to_swc.py).
packages=(
  build-essential cmake git pkg-config ca-certificates clang-format ccache time clang libclang-rt-14-dev
  libeigen3-dev libniftiio-dev libgiftiio-dev libgtest-dev zlib1g-dev
  libcgal-dev libdraco-dev draco libtinygltf-dev nlohmann-json3-dev
  emscripten chromium mricron-data xvfb
  python3-numpy python3-scipy python3-vtk9 python3-gmsh python3-nibabel connectome-workbench neuron python3-neuron
)
command -v node > /dev/null 2>&1 || packages+=(nodejs)
command -v npm > /dev/null 2>&1 || packages+=(npm)

installed() { dpkg-query -W -f='${Status}' "$1" 2> /dev/null | grep -q 'install ok installed'; }

missing=()
for p in "${packages[@]}"; do installed "$p" || missing+=("$p"); done

if ((${#missing[@]})); then
  sudo=()
  if [[ $(id -u) -ne 0 ]]; then
    command -v sudo > /dev/null || { echo "install_deps: need root (or sudo) to install: ${missing[*]}" >&2; exit 1; }
    sudo=(sudo -E)
  fi
  apt_opts=(-o DPkg::Lock::Timeout=600 -o APT::Get::Assume-Yes=true)
  echo "install_deps: missing Debian packages: ${missing[*]}"
  echo "install_deps: apt-get update"
  "${sudo[@]}" apt-get "${apt_opts[@]}" update -qq
  # Drop names the configured archives do not have, saying so, rather than failing the whole install.
  available=()
  for p in "${missing[@]}"; do
    cand=$(apt-cache policy "$p" 2> /dev/null | awk '/Candidate:/ {print $2}')
    if [[ -z $cand || $cand == "(none)" ]]; then
      echo "install_deps: WARNING: '$p' is not available from apt here; skipped" >&2
    else
      available+=("$p")
    fi
  done
  if ((${#available[@]})); then
    echo "install_deps: apt-get install ${available[*]}"
    "${sudo[@]}" apt-get "${apt_opts[@]}" install -y "${available[@]}"
  fi
else
  echo "install_deps: all ${#packages[@]} Debian packages present"
fi

# npm packages, pinned by the committed package-lock.json.  playwright-core
# downloads no browser; the variable makes sure nothing else tries to.
if [[ ! -d node_modules || ! -f node_modules/.package-lock.json || package-lock.json -nt node_modules/.package-lock.json ]]; then
  echo "install_deps: npm ci"
  PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund
else
  echo "install_deps: node_modules up to date with package-lock.json"
fi

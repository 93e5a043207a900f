#!/usr/bin/env bash
# Install the Debian packages blocksim needs, only those missing. Idempotent: when everything
# is installed it changes nothing and needs no network; `apt-get update` runs only when a
# package is missing. Runs apt-get as root, or through sudo when not root.
#
#   bash scripts/install-deps.sh            the packages to build and test (with those of the
#                                           packaging tests: `pip install .` in a venv with
#                                           Debian's setuptools, `cpack -G DEB` with dpkg-shlibdeps)
#   bash scripts/install-deps.sh sanitize   those plus the optional group for scripts/sanitize.sh
#                                           (clang 16, its sanitizer/libFuzzer runtimes, OpenMP
#                                           for SUNDIALS' CMake config, llvm-symbolizer)
set -euo pipefail

PACKAGES=(
  cmake g++ make
  libeigen3-dev libsundials-dev libsuitesparse-dev libboost-graph-dev libpugixml-dev libmuparser-dev
  doctest-dev
  groff-base
  gnuplot-nox
  libcairo2-dev ffmpeg
  libmatio-dev python3-scipy
  graphviz
  chromium
  libjs-three python3-pil
  python3-dev pybind11-dev python3-numpy python3-pytest
  python3-matplotlib python3-distributed
  python3-venv python3-pip python3-setuptools python3-wheel dpkg-dev
)
for group in "$@"; do
  case "$group" in
    sanitize) PACKAGES+=(clang-16 libclang-rt-16-dev libomp-16-dev llvm-16) ;;
    *) echo "install-deps: unknown package group '$group' (known: sanitize)" >&2; exit 2 ;;
  esac
done

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then SUDO="sudo"; else
    echo "install-deps: missing ${missing[*]} and not root (no sudo): install them as root" >&2
    exit 1
  fi
fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"

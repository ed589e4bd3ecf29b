#!/usr/bin/env bash
# Installs the Debian 12 packages drlf needs to build, test and run its demo. Idempotent: when
# everything is present it prints nothing and changes nothing; otherwise it runs `apt-get update`
# once and installs only what is missing (with sudo when not root). Never reads stdin.
# Extra package names as arguments are installed too (scripts/sanitize.sh: clang, libFuzzer).
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config
  libeigen3-dev libopenimageio-dev openimageio-tools libtbb-dev libhwy-dev libfftw3-dev
  libcli11-dev nlohmann-json3-dev libspdlog-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  ffmpeg libcairo2-dev
  libopencv-dev libraw-dev
  libhdf5-dev libxtensor-dev
  libepoxy-dev libegl-dev libgl-dev libgl1-mesa-dri libegl-mesa0 libglfw3-dev libimgui-dev
  xvfb xauth
  pybind11-dev python3-dev python3-numpy python3-pytest python3-dask python3-distributed python3-mypy
  python3-pip python3-setuptools python3-wheel python3-venv
  chromium nodejs
  "$@"
)

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${db:Status-Status}' "$p" 2>/dev/null || true)
  [[ $status == installed ]] || missing+=("$p")
done
((${#missing[@]} == 0)) && exit 0

if ! command -v apt-get >/dev/null 2>&1; then
  echo "setup.sh: apt-get not found; install these packages by hand: ${missing[*]}" >&2
  exit 1
fi
sudo=()
if ((EUID != 0)); then
  if ! command -v sudo >/dev/null 2>&1; then
    echo "setup.sh: not root and no sudo; install these packages as root: ${missing[*]}" >&2
    exit 1
  fi
  sudo=(sudo -n)
fi

echo "setup.sh: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -qq </dev/null
"${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" </dev/null >/dev/null

#!/usr/bin/env bash
# Installs the Debian 12 packages sfrida needs to build, test and run.
# Non-interactive and idempotent: packages already present are not touched,
# and `apt-get update` runs once, only when something is missing.
set -euo pipefail

packages=(
  build-essential cmake pkg-config git
  libeigen3-dev nlohmann-json3-dev libcli11-dev
  libopencv-dev
  libmujoco-dev libqhull-dev libosmesa6-dev
  liburdfdom-dev
  libsndfile1-dev libfftw3-dev libsamplerate0-dev zlib1g-dev libssl-dev
  libpocketsphinx-dev libsphinxbase-dev pocketsphinx-en-us
  libgtest-dev libgmock-dev libbenchmark-dev
  sox espeak-ng ffmpeg time bc libxml2-utils
  clang-14 libclang-rt-14-dev
  chromium
  slurm-wlm munge
  libtorch-dev python3-torch pybind11-dev python3-numpy python3-pytest
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "setup: installing ${missing[*]}"
$SUDO env DEBIAN_FRONTEND=noninteractive apt-get update -q
$SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"

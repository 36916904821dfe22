#!/usr/bin/env bash
# Installs the Debian 12 packages vfe needs, only those missing. Run as root (or with sudo available).
set -euo pipefail
packages=(
  build-essential cmake ccache clang-format
  libeigen3-dev libmujoco-dev libqhull-dev libhdf5-dev hdf5-tools libcli11-dev libtomlplusplus-dev nlohmann-json3-dev
  libgtest-dev libbenchmark-dev libceres-dev libomp-dev libnlopt-dev
  python3 python3-numpy python3-h5py python3-matplotlib python3-pytest
  slurm-wlm munge  # the real-Slurm test (experiments/sweep/slurm_test.sh)
)
if [ "${VFE_WITH_BROWSER:-0}" = 1 ]; then packages+=(chromium); fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "vfe setup: installing ${missing[*]}"
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  $sudo_cmd apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

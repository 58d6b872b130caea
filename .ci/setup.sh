#!/usr/bin/env bash
# Installs the Debian 12 packages graspcheck needs, only those that are missing. Idempotent.
set -euo pipefail
packages=(
  build-essential cmake pkg-config ccache
  libbullet-dev libbullet-extras-dev libeigen3-dev libcgal-dev libgmp-dev libmpfr-dev
  libassimp-dev liburdfdom-dev libosmesa6-dev libqhull-dev libpng-dev libdeflate-dev libstb-dev libcairo2-dev
  nlohmann-json3-dev libcli11-dev libhdf5-dev libyaml-cpp-dev libminizip-dev libgtest-dev libbenchmark-dev fonts-dejavu-core tmux
  python3 python3-dev python3-numpy python3-pybind11 pybind11-dev python3-pytest git
  clang libclang-rt-14-dev llvm-14
)
if [ "${GRASPCHECK_WITH_BROWSER:-1}" = 1 ]; then packages+=(chromium); fi
if [ "${GRASPCHECK_WITH_SLURM:-1}" = 1 ]; then packages+=(slurm-wlm munge); fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "graspcheck setup: installing ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

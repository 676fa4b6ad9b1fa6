#!/usr/bin/env bash
# Installs every Debian 12 package motomu's build, tests and benchmarks need.
# munge and slurm-wlm: the single-node cluster of the Slurm test (scripts/slurm_local.sh; the
# packages' own services need /etc/slurm/slurm.conf and are not used).
# Idempotent: only missing packages are installed. Works as root; uses sudo otherwise.
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config git
  libeigen3-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libfmt-dev
  coinor-libipopt-dev libnlopt-cxx-dev libceres-dev
  libgtest-dev libgmock-dev googletest libbenchmark-dev
  gnuplot-nox doxygen
  libfftw3-dev libsndfile1-dev python3-numpy python3-scipy
  clang libclang-rt-14-dev time
  pybind11-dev python3-dev python3-pytest python3-matplotlib python3-yaml
  python3-nbclient python3-ipykernel
  munge slurm-wlm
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

if [ "$(id -u)" -eq 0 ]; then
  sudo_cmd=()
else
  sudo_cmd=(sudo)
fi
echo "setup: installing ${missing[*]}"
"${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update -q
"${sudo_cmd[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}"

#!/usr/bin/env bash
# Install the Debian 12 packages pickopt builds with, when any is missing (run as root, or with sudo).
set -euo pipefail
packages=(build-essential cmake pkg-config
  libeigen3-dev libceres-dev coinor-libipopt-dev libnlopt-cxx-dev libyaml-cpp-dev nlohmann-json3-dev
  libcli11-dev libfmt-dev libgtest-dev libgmock-dev libbenchmark-dev liburdfdom-dev libopenmpi-dev openmpi-bin
  gnuplot-nox libpcg-cpp-dev liborocos-kdl-dev
  clang libclang-rt-14-dev)  # clang + its runtime: the libFuzzer targets (fuzz/, scripts/run-fuzzers.sh)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} Debian packages present"
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
sudo_cmd=()
[ "$(id -u)" -eq 0 ] || sudo_cmd=(sudo)
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -q
"${sudo_cmd[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"

#!/usr/bin/env bash
# Installs the Debian packages taylorc needs, only those that are missing.
set -euo pipefail
packages=(
  cmake make g++ pkg-config
  libboost-dev libeigen3-dev libcli11-dev nlohmann-json3-dev
  googletest libgtest-dev libbenchmark-dev
  llvm-19-dev libtbb-dev libopenmpi-dev openmpi-bin
  clang-19 libclang-rt-19-dev libfuzzer-19-dev  # make check-sanitize (ASan/UBSan runtimes), make fuzz (docs/hardening.md)
  python3 python3-matplotlib libnlopt-cxx-dev
  python3-dev pybind11-dev python3-numpy python3-pytest
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"

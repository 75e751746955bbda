#!/usr/bin/env bash
# Installs the Debian 12 packages pivol needs to build and test, if any are missing (numpy and
# OpenImageIO's Python bindings serve tools/make_sky.py; pybind11, the Python headers and pytest
# the Python module and its tests; Chromium the test of pivol compare's report.html).
# As root it runs apt-get itself; otherwise it prints the one command to run and fails.
set -euo pipefail
packages=(
  cmake make g++ pkg-config
  libembree-dev libtbb-dev libopenexr-dev libpng-dev zlib1g-dev libopenimageio-dev openimageio-tools
  libopenvdb-dev libboost-iostreams-dev libglm-dev
  nlohmann-json3-dev libcli11-dev libtinyobjloader-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  gnuplot-nox fonts-dejavu-core clang-format
  mpich libmpich-dev
  python3-numpy python3-openimageio
  pybind11-dev python3-dev python3-pytest chromium
)
# Targets that need more (make fuzz) name their extra packages here.
# shellcheck disable=SC2206
packages+=(${PIVOL_EXTRA_PACKAGES:-})
missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
[ ${#missing[@]} -eq 0 ] && exit 0
if [ "$(id -u)" -ne 0 ]; then
  echo "pivol needs these Debian packages; install them with:" >&2
  echo "  sudo apt-get install -y ${missing[*]}" >&2
  exit 1
fi
echo "Installing: ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null

#!/usr/bin/env bash
# Installs Gravida's build and test dependencies from Debian 12 packages.
# Idempotent: packages already present are skipped by apt; run as root (or with sudo).
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build pkg-config
  libvtk9-dev libvtk9-qt-dev libinsighttoolkit5-dev libeigen3-dev libtet1.5-dev
  qtbase5-dev libgtest-dev libgmock-dev libbenchmark-dev libnanoflann-dev
  nlohmann-json3-dev libcli11-dev libcgal-dev libgdcm-dev zlib1g-dev
  libhdf5-dev hdf5-tools mricron-data chromium
  xvfb xauth libgl1-mesa-dri
  xdotool imagemagick
  snakemake
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
echo "install-deps: done"

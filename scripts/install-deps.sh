#!/usr/bin/env bash
# Installs everything AOAS Sky Studio builds and tests with, from Debian 12 packages.
# Run as root (CI) or with sudo available.
set -euo pipefail
packages=(
  cmake ninja-build g++ pkg-config python3
  clang libclang-rt-dev
  libglm-dev nlohmann-json3-dev libcli11-dev doctest-dev libbenchmark-dev
  libopenimageio-dev openimageio-tools
  libegl-dev libgl-dev libepoxy-dev libglfw3-dev libimgui-dev libstb-dev
  glslang-tools xvfb xauth chromium
  blender python3-numpy
)
command -v node >/dev/null && command -v npm >/dev/null || packages+=(nodejs npm)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

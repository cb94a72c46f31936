#!/usr/bin/env bash
# Installs the Debian packages the build, the planner and the tests need, when they are missing.
# --fuzz: also clang and its sanitizer runtimes (libFuzzer), for scripts/run-sanitizers.sh fuzz.
set -euo pipefail
packages=(
  cmake ninja-build g++ pkg-config
  libeigen3-dev libnlopt-dev libnlopt-cxx-dev libgeographiclib-dev
  qt6-base-dev qt6-base-dev-tools libqt6opengl6-dev qt6-charts-dev qt6-svg-dev
  libopenscenegraph-dev
  libgtest-dev libbenchmark-dev
  xvfb xauth libgl1-mesa-dri
)
if [ "${1:-}" = "--fuzz" ]; then
  packages+=(clang-14 libclang-rt-14-dev clang)
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
echo "installing: ${missing[*]}"
sudo=""
[ "$(id -u)" -ne 0 ] && sudo="sudo"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"

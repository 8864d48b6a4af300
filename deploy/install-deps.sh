#!/usr/bin/env bash
# Installs every Debian 12 package that building, testing and running the demo of tunnelguard needs.
# Non-interactive and idempotent: packages already present are left alone; run as root (or via sudo).
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake ninja-build pkg-config clang lld libclang-rt-14-dev git
  # point clouds, maths, images
  libpcl-dev libeigen3-dev libopencv-dev libqhull-dev
  # transports and devices
  liblcm-dev liblcm-bin liblcm-java libjchart2d-java default-jdk-headless
  libmodbus-dev libaravis-dev aravis-tools libv4l-dev can-utils linuxptp libjpeg-dev
  # libraries we build on instead of hand-writing
  libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libspdlog-dev libsystemd-dev
  # tests and benchmarks
  libgtest-dev libgmock-dev libbenchmark-dev mbpoll python3 python3-venv
  iproute2 procps xvfb imagemagick
)

if [[ $(id -u) -ne 0 ]]; then
  exec sudo --preserve-env=DEBIAN_FRONTEND "$0" "$@"
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi

echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
echo "install-deps: done"

#!/usr/bin/env bash
# Installs the Debian 12 packages omninav needs, only those that are missing.
# Idempotent: when everything is present it only runs `dpkg-query` and returns.
set -euo pipefail

PACKAGES=(
  build-essential cmake ninja-build ccache pkg-config
  libeigen3-dev libceres-dev libyaml-cpp-dev libcli11-dev nlohmann-json3-dev zlib1g-dev libjpeg-dev
  libpng-dev
  libopencv-dev libopencv-contrib-dev
  libgtest-dev libgmock-dev libbenchmark-dev libopengv-dev
  clang-format
  # The Python module (python/) and its tests; Chromium opens report.html in the browser test.
  pybind11-dev python3-dev python3-numpy python3-pytest chromium
  # ROS 1 (src/ros, src/bag): roscpp and the messages, rosbag, cv_bridge, tf2, rosmaster, roslaunch.
  # rosbag's headers include pluginlib's, which need class_loader, rcpputils, rcutils, ament_index.
  ros-core-dev libcv-bridge-dev libtf2-ros-dev python3-rosmaster python3-roslaunch
  pluginlib-dev libclass-loader-dev librcpputils-dev librcutils-dev libament-index-cpp-dev
)

missing=()
for p in "${PACKAGES[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$p")
done

if ((${#missing[@]} == 0)); then
  exit 0
fi

SUDO=()
if [[ $(id -u) -ne 0 ]]; then
  command -v sudo >/dev/null || { echo "deps: need root or sudo to install: ${missing[*]}" >&2; exit 1; }
  SUDO=(sudo)
fi

echo "deps: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
if ! "${SUDO[@]}" apt-get install -y --no-install-recommends "${missing[@]}"; then
  # A fresh machine may have no package lists yet.
  "${SUDO[@]}" apt-get update
  "${SUDO[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
fi

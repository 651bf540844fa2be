#!/usr/bin/env bash
# One install script for the host (make setup) and the Docker image, so they cannot drift.
# Installs Debian 12's ROS 1 / PCL / KDL packages and the Python venv. Idempotent.
set -euo pipefail

REPO_ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
VENV="${BAGPICK_VENV:-$REPO_ROOT/.venv}"
STAMP_DIR="$REPO_ROOT/.setup"
mkdir -p "$STAMP_DIR"

APT_PACKAGES=(
  build-essential cmake pkg-config
  ros-core-dev libroscpp-dev python3-rospy catkin python3-catkin-pkg python3-rospkg
  libnodeletlib-dev libnodeletlib-tools pluginlib-dev
  libpcl-dev libpcl-ros-dev libpcl-conversions-dev pcl-ros-tools
  libmessage-filters-dev python3-message-filters
  liborocos-kdl-dev libkdl-parser-dev liburdf-dev liburdfdom-dev
  libtf2-ros-dev python3-tf2-ros libtf2-eigen-dev libtf2-geometry-msgs-dev python3-tf2-geometry-msgs
  libstd-msgs-dev libgeometry-msgs-dev libsensor-msgs-dev libtrajectory-msgs-dev
  python3-std-msgs python3-geometry-msgs python3-sensor-msgs
  libeigen3-dev nlohmann-json3-dev
  libyaml-cpp-dev
  python3-rosbag librosbag-dev python3-rostest librostest-dev ros-message-generation ros-message-runtime
  python3-genmsg python3-genpy python3-gencpp
  python3-cv-bridge python3-opencv python3-numpy python3-yaml python3-venv python3-pytest
  libgtest-dev googletest
  python3-roslaunch rosbash rosout libtopic-tools-dev python3-rostopic python3-rosnode python3-rosparam
)

apt_stamp="$STAMP_DIR/apt.$(printf '%s\n' "${APT_PACKAGES[@]}" | md5sum | cut -c1-12)"
if [ ! -f "$apt_stamp" ]; then
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${APT_PACKAGES[@]}"
  touch "$apt_stamp"
fi

# Python deps that Debian does not ship. --system-site-packages keeps rospy, tf2_ros
# and cv_bridge importable from the venv.
PIP_REQS="$REPO_ROOT/docker/requirements.txt"
pip_stamp="$STAMP_DIR/pip.$(md5sum "$PIP_REQS" | cut -c1-12)"
if [ ! -x "$VENV/bin/python" ] || [ ! -x "$VENV/bin/pip" ]; then
  rm -rf "$VENV" "$STAMP_DIR"/pip.*  # a venv cut short (no pip) is made anew
  /usr/bin/python3 -m venv --system-site-packages "$VENV"
fi
if [ ! -f "$pip_stamp" ]; then
  "$VENV/bin/pip" install -q --upgrade pip
  "$VENV/bin/pip" install -q -r "$PIP_REQS"
  touch "$pip_stamp"
fi
echo "install_deps: apt packages and venv ($VENV) ready"

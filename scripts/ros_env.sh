#!/usr/bin/env bash
# Usage: ros_env.sh DEVEL_DIR CMD... : runs CMD with the catkin devel space sourced and
# Debian's /usr/bin/python3 ahead of pyenv (ROS's Python).
set -e
devel="$1"; shift
if [ ! -f "$devel/setup.bash" ]; then
  echo "ros_env.sh: $devel/setup.bash missing; run 'make build' first" >&2
  exit 2
fi
cmd=("$@")
set --  # setup.bash reads "$@": give it none of CMD's arguments
# shellcheck disable=SC1091
set +u; source "$devel/setup.bash"; set -u
export ROS_HOME="${ROS_HOME:-$(cd "$devel/.." && pwd)/.ros}"
exec "${cmd[@]}"

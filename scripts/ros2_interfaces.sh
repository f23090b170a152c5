#!/usr/bin/env bash
# Build ros2/'s interface packages (tactree_msgs, and control_msgs' FollowJointTrajectory and GripperCommand) into
# the virtual environment, with cmake and the ROS 2 Jazzy wheels of the `ros2` extra, no colcon. Idempotent: a
# package is rebuilt only when one of its files is newer than its last build.
#   ros2_interfaces.sh [VENV]   (default: .venv)
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
venv=$(cd "${1:-$here/.venv}" && pwd)
py="$venv/bin/python"
# The wheels' exported CMake files name the Python and NumPy headers of the machine that built them; point them at ours.
include=$("$py" -c "import sysconfig; print(sysconfig.get_paths()['include'])")
numpy_include=$("$py" -c "import numpy; print(numpy.get_include())")
builder='/opt/python/cp3[0-9]+-cp3[0-9]+'
{ grep -rlZ -E --include='*.cmake' "$builder/" "$venv/share" 2>/dev/null || true; } \
  | xargs -0 -r sed -i -E -e "s#$builder/lib/python3\.[0-9]+/site-packages/numpy/(_core|core)/include#$numpy_include#g" \
                          -e "s#$builder/include/python3\.[0-9]+#$include#g"
for pkg in control_msgs tactree_msgs; do
  src="$here/ros2/$pkg"
  stamp="$venv/share/$pkg/.tactree-built"
  if [ -f "$stamp" ] && [ -z "$(find "$src" -newer "$stamp" -type f | head -1)" ]; then
    continue
  fi
  build=$(mktemp -d)
  echo "tactree setup: building ROS 2 interfaces $pkg" >&2
  if ! (cd "$build" \
        && cmake "$src" -DCMAKE_INSTALL_PREFIX="$venv" -DCMAKE_PREFIX_PATH="$venv" -DPython3_EXECUTABLE="$py" \
             -DBUILD_TESTING=OFF >cmake.log 2>&1 \
        && make -j"$(nproc)" install >make.log 2>&1); then
    cat "$build"/cmake.log "$build"/make.log 2>/dev/null | tail -40 >&2
    echo "tactree setup: building $pkg failed (log above)" >&2
    exit 1
  fi
  rm -rf "$build"
  touch "$stamp"
done

#!/usr/bin/env bash
# Creates the python venv of the interop tests (test/interop) if it is missing
# what a test needs, from PyPI:
#   test/interop/setup.sh BUILD_DIR        → canopen + python-can (socketcand interface)
#   test/interop/setup.sh BUILD_DIR urdf   → mujoco + pin (Pinocchio) + numpy
# Both go into one venv, BUILD_DIR/interop-venv. Prints the venv's python on
# the last line. Idempotent; exits 0 when the venv is ready, 1 when it cannot
# be created (no python3-venv, no network).
set -euo pipefail
build_dir="${1:?usage: setup.sh BUILD_DIR [can|urdf]}"
set_name="${2:-can}"
venv="$build_dir/interop-venv"
# Pinned: the versions the harnesses were written against (CANopen:
# rt_can_anchors.md §7; URDF: docs/robot-format.md §Loading the URDF in other tools).
case "$set_name" in
  can) reqs=("canopen==2.4.1" "python-can==4.6.1"); imports="canopen, can" ;;
  urdf) reqs=("mujoco==4.2.0" "pin==4.1.0" "numpy==2.4.6"); imports="mujoco, pinocchio, numpy" ;;
  *) echo "setup.sh: unknown requirement set '$set_name' (can, urdf)" >&2; exit 1 ;;
esac
if [[ ! -x "$venv/bin/python" ]] || ! "$venv/bin/python" -c "import $imports" 2>/dev/null; then
  [[ -x "$venv/bin/python" ]] ||
    python3 -m venv "$venv" >&2 || { echo "setup.sh: python3 -m venv failed (apt install python3-venv)" >&2; exit 1; }
  "$venv/bin/python" -m pip install --quiet --disable-pip-version-check "${reqs[@]}" >&2 ||
    { echo "setup.sh: pip install ${reqs[*]} failed (is PyPI reachable?)" >&2; exit 1; }
fi
echo "$venv/bin/python"

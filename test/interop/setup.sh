#!/usr/bin/env bash
# Creates the python venv for the CANopen interop test (test/interop) if it
# is missing: python canopen + python-can (socketcand interface) from PyPI.
#   test/interop/setup.sh BUILD_DIR      → BUILD_DIR/interop-venv
# Prints the venv's python on the last line. Idempotent; exits 0 when the
# venv is ready, 1 when it cannot be created (no python3-venv, no network).
set -euo pipefail
build_dir="${1:?usage: setup.sh BUILD_DIR}"
venv="$build_dir/interop-venv"
# Pinned: the versions the harness was written against (rt_can_anchors.md §7).
reqs=("canopen==2.4.1" "python-can==4.6.1")
if [[ ! -x "$venv/bin/python" ]] || ! "$venv/bin/python" -c "import canopen, can" 2>/dev/null; then
  python3 -m venv "$venv" >&2 || { echo "setup.sh: python3 -m venv failed (apt install python3-venv)" >&2; exit 1; }
  "$venv/bin/python" -m pip install --quiet --disable-pip-version-check "${reqs[@]}" >&2 ||
    { echo "setup.sh: pip install ${reqs[*]} failed (is PyPI reachable?)" >&2; exit 1; }
fi
echo "$venv/bin/python"

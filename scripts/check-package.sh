#!/usr/bin/env bash
# Installs a configured and built pkmcore tree into a scratch prefix, then
# configures, builds and runs test/consumer against that prefix only:
#   1. pkm_consumer_core — find_package(pkmcore), pkm::core, -fno-exceptions
#      -fno-rtti, configured with yaml-cpp, urdfdom, SUNDIALS, Ceres and
#      Threads made unfindable (a firmware project must not need them);
#   2. pkm_consumer_io — find_package(pkmcore COMPONENTS io), loads the
#      installed huang2025.yaml; pkm_consumer_all — every installed component
#      (io, sim, rt, …) found and linked (full builds only; a PKM_CORE_ONLY
#      tree installs only the core);
#   3. examples/cpp — the three C++ examples, built from the prefix and run
#      (full builds only);
#   4. the Python module `pkmcore` imported from the prefix alone (when built).
# Each checks huang2025 inverse kinematics at the zero pose z = α = β = 0 (h = 0.2537715508 m).
#
#   scripts/check-package.sh BUILD_DIR [WORK_DIR]
# WORK_DIR (prefix and consumer builds) defaults to a temporary directory that
# is removed afterwards. Exits non-zero on any failure.
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build_dir=${1:?usage: scripts/check-package.sh BUILD_DIR [WORK_DIR]}
build_dir=$(cd "$build_dir" && pwd)
if [[ $# -ge 2 ]]; then
  work=$2
  rm -rf "$work"
  mkdir -p "$work"
else
  work=$(mktemp -d "${TMPDIR:-/tmp}/pkmcore-package.XXXXXX")
  trap 'rm -rf "$work"' EXIT
fi
work=$(cd "$work" && pwd)
prefix=$work/prefix
jobs=${PKM_JOBS:-2}
generator=()
if command -v ninja >/dev/null 2>&1; then generator=(-G Ninja); fi

echo "check-package: installing $build_dir into $prefix"
if ! cmake --install "$build_dir" --prefix "$prefix" >"$work/install.log" 2>&1; then
  cat "$work/install.log" >&2
  echo "check-package: cmake --install failed" >&2
  exit 1
fi
config_dir=$(dirname "$(find "$prefix" -name pkmcoreConfig.cmake -print -quit)")
if [[ ! -f "$config_dir/pkmcoreConfig.cmake" ]]; then
  echo "check-package: no pkmcoreConfig.cmake under $prefix" >&2
  exit 1
fi
# A full build must install the io component; a PKM_CORE_ONLY build has none.
core_only=$(sed -n 's/^PKM_CORE_ONLY:BOOL=//p' "$build_dir/CMakeCache.txt")
with_io=ON
if [[ $core_only == ON ]]; then
  with_io=OFF
elif [[ ! -f "$config_dir/pkmcore-io-targets.cmake" ]]; then
  echo "check-package: full build but no io component installed in $config_dir" >&2
  exit 1
fi

# Only the scratch prefix may provide pkmcore: no package registry, and the
# found pkmcore_DIR is checked below.
common=("${generator[@]}" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix"
        -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF)

check_found_in_prefix() {
  local found
  found=$(sed -n 's/^pkmcore_DIR:PATH=//p' "$1/CMakeCache.txt")
  if [[ "$found" != "$config_dir" ]]; then
    echo "check-package: consumer found pkmcore at '$found', not in $config_dir" >&2
    exit 1
  fi
}

# What only the host-side components use: a pkm::core consumer must configure
# with all of it unfindable.
no_host_packages=()
for package in yaml-cpp urdfdom SUNDIALS Ceres Threads; do
  no_host_packages+=(-DCMAKE_DISABLE_FIND_PACKAGE_$package=ON)
done
echo "check-package: consumer 1/2 (core only; yaml-cpp, urdfdom, SUNDIALS, Ceres, Threads disabled)"
cmake -S "$repo/test/consumer" -B "$work/consumer-core" "${common[@]}" \
  -DPKM_CONSUMER_WITH_IO=OFF \
  --no-warn-unused-cli "${no_host_packages[@]}"
check_found_in_prefix "$work/consumer-core"
cmake --build "$work/consumer-core" -j"$jobs"
"$work/consumer-core/pkm_consumer_core"

if [[ $with_io == ON ]]; then
  echo "check-package: consumer 2/2 (COMPONENTS io, then every component)"
  cmake -S "$repo/test/consumer" -B "$work/consumer-io" "${common[@]}" -DPKM_CONSUMER_WITH_IO=ON
  check_found_in_prefix "$work/consumer-io"
  cmake --build "$work/consumer-io" -j"$jobs" --target pkm_consumer_io pkm_consumer_all
  "$work/consumer-io/pkm_consumer_io"
  "$work/consumer-io/pkm_consumer_all"

  # The C++ examples a user copies (examples/cpp/): built from the installed
  # package only, and each run (each checks its own result and exits 1 otherwise).
  echo "check-package: examples/cpp (ik_fk, inverse_dynamics, closed_loop_simulation)"
  cmake -S "$repo/examples/cpp" -B "$work/examples" "${common[@]}" -DCMAKE_CXX_FLAGS="-Werror"
  check_found_in_prefix "$work/examples"
  cmake --build "$work/examples" -j"$jobs"
  for example in ik_fk inverse_dynamics closed_loop_simulation; do
    echo "check-package: running examples/cpp $example"
    "$work/examples/$example"
  done

  # The Python module from the prefix (issue #16: `import pkmcore` after install),
  # when the tree built it: imported from the prefix only, the installed robot file
  # loaded by path, inverse kinematics at the zero pose z = α = β = 0.
  # The interpreter the module was built for (Python3_EXECUTABLE, CMakeLists.txt),
  # not whatever python3 comes first on PATH.
  python_dir=$(sed -n 's/^PKM_PYTHON_INSTALL_DIR:STRING=//p' "$build_dir/CMakeCache.txt")
  python=$(sed -n 's/^Python3_EXECUTABLE:FILEPATH=//p' "$build_dir/CMakeCache.txt")
  if [[ -n $python_dir && -n $python ]] && compgen -G "$prefix/$python_dir/pkmcore*.so" >/dev/null; then
    echo "check-package: $python -c 'import pkmcore' from $prefix/$python_dir"
    (cd "$work" && PYTHONPATH="$prefix/$python_dir" PYTHONNOUSERSITE=1 "$python" - "$prefix" "$python_dir" <<'PY'
import os, sys
import pkmcore
prefix, python_dir = sys.argv[1], sys.argv[2]
where = os.path.realpath(pkmcore.__file__)
if not where.startswith(os.path.realpath(os.path.join(prefix, python_dir))):
    sys.exit(f"check-package: pkmcore imported from {where}, not from the prefix")
robot = pkmcore.load_robot(os.path.join(prefix, "share/pkmcore/robots/huang2025.yaml"))
h = robot.inverse_kinematics([[0.0, 0.0, 0.0]]).h
if h.shape != (1, 3) or abs(h - 0.2537715508).max() > 1e-10:
    sys.exit(f"check-package: installed pkmcore gives h = {h}")
print(f"check-package: installed pkmcore {pkmcore.__version__}: h = {h[0]} m at the zero pose: OK")
PY
    )
  else
    echo "check-package: no Python module in this tree (PKM_BUILD_PYTHON off or pybind11 missing)"
  fi
else
  echo "check-package: consumer 2/2 not applicable: PKM_CORE_ONLY build installs only pkm::core"
fi
echo "check-package: OK ($build_dir)"

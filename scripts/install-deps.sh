#!/usr/bin/env bash
# Installs the Debian 12 packages pkmcore needs, only those that are missing.
#
#   scripts/install-deps.sh            # run it
#   source scripts/install-deps.sh     # or source it, then: pkm_install_deps
#
# Checks each package with dpkg-query first; if any is missing, runs
# `apt-get update` once and `apt-get install -y --no-install-recommends` on the
# missing ones, through sudo when not root. Does nothing when all are present.

# Build and test dependencies (gnuplot-nox draws the plots of `pkm ... --plot`;
# libcsv-dev is what pkm::io reads CSV tables with, src/io/csv.cpp; libtinyxml-dev
# is urdfdom's XML parser, which src/io/urdf.cpp uses for <loop_joint>;
# pybind11-dev and python3-dev build the Python module, python/, whose tests
# need python3-numpy and python3-pytest, and whose examples, examples/python/,
# draw with python3-matplotlib; docs/python.md).
PKM_APT_PACKAGES=(
  libeigen3-dev libceres-dev libsundials-dev liburdfdom-dev libgtest-dev
  libbenchmark-dev libyaml-cpp-dev libcli11-dev cmake ninja-build g++ gnuplot-nox
  libcsv-dev libtinyxml-dev
  pybind11-dev python3-dev python3-numpy python3-pytest python3-matplotlib
)
# The interop tests (ctest -L interop: CANopen, and the URDF in MuJoCo and
# Pinocchio) run python canopen, mujoco and pin from a venv that
# test/interop/setup.sh makes with pip (PyPI).
PKM_APT_PACKAGES_CAN=(python3 python3-venv)
# The API reference (target docs, the docs stage of scripts/test.sh).
PKM_APT_PACKAGES_DOCS=(doxygen)
# The libFuzzer targets (fuzz/, preset fuzz, scripts/fuzz.sh): clang 14 and its
# runtime libraries (libFuzzer, ASan, UBSan).
PKM_APT_PACKAGES_FUZZ=(clang-14 libclang-rt-14-dev)
# The firmware cross build and its emulation (examples/firmware/,
# scripts/firmware-qemu.sh, the firmware-qemu stage): the GNU Arm Embedded
# compiler with newlib and its C++ library, and QEMU's mps2 boards.
PKM_APT_PACKAGES_FIRMWARE=(gcc-arm-none-eabi libstdc++-arm-none-eabi-newlib libnewlib-arm-none-eabi qemu-system-arm)

# Prints the packages of "$@" that are not installed, one per line.
pkm_missing_packages() {
  local package status
  for package in "$@"; do
    status=$(dpkg-query -W -f='${db:Status-Status}' "$package" 2>/dev/null || true)
    if [[ "$status" != "installed" ]]; then
      echo "$package"
    fi
  done
}

pkm_install_deps() {
  if ! command -v dpkg-query >/dev/null 2>&1; then
    echo "install-deps: dpkg-query not found; this script is for Debian 12." >&2
    echo "install-deps: install by hand: ${PKM_APT_PACKAGES[*]} ${PKM_APT_PACKAGES_CAN[*]} ${PKM_APT_PACKAGES_FUZZ[*]} ${PKM_APT_PACKAGES_FIRMWARE[*]}" >&2
    return 1
  fi
  local missing
  mapfile -t missing < <(pkm_missing_packages "${PKM_APT_PACKAGES[@]}" "${PKM_APT_PACKAGES_CAN[@]}" "${PKM_APT_PACKAGES_FUZZ[@]}" "${PKM_APT_PACKAGES_FIRMWARE[@]}" "${PKM_APT_PACKAGES_DOCS[@]}")
  if [[ ${#missing[@]} -eq 0 ]]; then
    echo "install-deps: all $((${#PKM_APT_PACKAGES[@]} + ${#PKM_APT_PACKAGES_CAN[@]} + ${#PKM_APT_PACKAGES_FUZZ[@]} + ${#PKM_APT_PACKAGES_FIRMWARE[@]} + ${#PKM_APT_PACKAGES_DOCS[@]})) packages present"
    return 0
  fi
  local -a sudo=()
  if [[ $(id -u) -ne 0 ]]; then
    if ! command -v sudo >/dev/null 2>&1; then
      echo "install-deps: missing ${missing[*]}; not root and no sudo: install them as root" >&2
      return 1
    fi
    sudo=(sudo)
  fi
  echo "install-deps: installing ${missing[*]}"
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get update
  "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive \
    apt-get install -y --no-install-recommends "${missing[@]}"
  mapfile -t missing < <(pkm_missing_packages "${PKM_APT_PACKAGES[@]}" "${PKM_APT_PACKAGES_CAN[@]}" "${PKM_APT_PACKAGES_FUZZ[@]}" "${PKM_APT_PACKAGES_FIRMWARE[@]}" "${PKM_APT_PACKAGES_DOCS[@]}")
  if [[ ${#missing[@]} -ne 0 ]]; then
    echo "install-deps: still missing after apt-get: ${missing[*]}" >&2
    return 1
  fi
}

# Executed rather than sourced: install now.
if [[ "${BASH_SOURCE[0]}" == "$0" ]]; then
  set -euo pipefail
  pkm_install_deps
fi

#!/usr/bin/env bash
# Builds and runs every pkmcore test (what CI runs: .ci/run). Installs what is
# missing first (Debian 12, apt). Stages, each timed:
#   1. ci        Release, warnings as errors, everything; every public header of
#                the compiled libraries alone; ctest runs every test (unit,
#                timing, …; the `package` test is stage 6)
#   docs         the Doxygen API reference (target docs); a documentation error in a
#                public header fails (cmake/PkmApiDocs.cmake)
#   2. asan      AddressSanitizer + UndefinedBehaviorSanitizer build of the areas
#                that handle raw memory, threads, sockets, C libraries; unit tests
#   3. firmware  PKM_CORE_ONLY with -fno-exceptions -fno-rtti: every public core
#                header in one TU (pkm_core_firmware_check) and each header alone
#   4. firmware-qemu  the controller core on a microcontroller (scripts/firmware-qemu.sh):
#                cross builds of examples/firmware/ (Cortex-M7 double and float,
#                Cortex-M4F float; build-fw-m7, build-fw-m7-float, build-fw-m4f), each
#                run under QEMU (mps2-an500 / mps2-an386): the closed loop completes,
#                no allocator in the link map, no double arithmetic in the float
#                images' controller step, the stack within its bound, tracking
#                within 5 µm / 5e-5 rad of the host `pkm run` (needs the ci stage's pkm)
#   5. fuzz      the libFuzzer targets (preset fuzz, clang-14): each one for
#                PKM_FUZZ_SECONDS (default 8) from its seed corpus; fails on any
#                finding (scripts/fuzz.sh)
#   6. package   install into a scratch prefix, build and run test/consumer
#                (find_package(pkmcore)) — for the full and the core-only tree —
#                and the C++ examples (examples/cpp/) against the full tree's install
# Exits non-zero on the first failure.
#
#   scripts/test.sh
# Environment: PKM_JOBS (build parallelism, default 2 — CI has 2 cores),
# PKM_BUILD_DIR_PREFIX (default <repo>/build-: build-ci, build-asan, build-firmware,
# build-fuzz, build-fw-m7, …), PKM_FUZZ_SECONDS (per fuzz target, default 8),
# PKM_FW_DURATION_S (simulated seconds of the firmware runs, default 2),
# PKM_TEST_STAGES (default "ci docs asan firmware firmware-qemu fuzz package"; a subset for
# local runs — package installs the ci and firmware trees and firmware-qemu runs
# the ci tree's pkm, so they must be built).
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$repo"
jobs=${PKM_JOBS:-2}
build_prefix=${PKM_BUILD_DIR_PREFIX:-$repo/build-}
ci_dir=${build_prefix}ci
asan_dir=${build_prefix}asan
firmware_dir=${build_prefix}firmware
fuzz_dir=${build_prefix}fuzz
stages=" ${PKM_TEST_STAGES:-ci docs asan firmware firmware-qemu fuzz package} "
wanted() { [[ $stages == *" $1 "* ]]; }

stage_name=setup
t_start=$SECONDS
timings=()
on_exit() {
  local rc=$?
  if [[ $rc -ne 0 ]]; then
    echo "test.sh: FAILED (exit $rc) in stage \"$stage_name\" after $((SECONDS - t_start)) s" >&2
  fi
}
trap on_exit EXIT

# stage NAME — starts a timed stage; stage_done prints its timing line.
stage() {
  stage_name=$1
  stage_t0=$SECONDS
  echo
  echo "=== test.sh: stage $stage_name"
}
stage_done() {
  local line
  line=$(printf 'test.sh: stage %-13s %4d s' "$stage_name" $((SECONDS - stage_t0)))
  timings+=("$line")
  echo "=== $line"
}

stage deps
# shellcheck source=scripts/install-deps.sh
source "$repo/scripts/install-deps.sh"
pkm_install_deps
stage_done

if wanted ci; then
  stage ci
  cmake --preset ci -B "$ci_dir"
  cmake --build "$ci_dir" -j"$jobs"
  # Every public header of the compiled libraries on its own, against only the
  # dependencies its library declares (VERIFY_INTERFACE_HEADER_SETS; the core
  # headers are checked in the firmware stage, with -fno-exceptions -fno-rtti).
  verify_targets=()
  # The target list is read once into a variable: `ninja … | grep -q` under pipefail fails
  # when grep stops at its first match and ninja dies of SIGPIPE writing the rest (a race
  # that grows with the number of targets).
  ninja_targets=$(ninja -C "$ci_dir" -t targets all 2>/dev/null)
  for lib in io sim rt can runs ident; do
    if grep -q "^pkm_${lib}_verify_interface_header_sets:" <<<"$ninja_targets"; then
      verify_targets+=("pkm_${lib}_verify_interface_header_sets")
    fi
  done
  cmake --build "$ci_dir" -j"$jobs" --target "${verify_targets[@]}"
  # Everything but the `package` label (the package stage runs that check itself) and the
  # long fault soak (`soak`: ctest -L soak; its short variant is a unit test), one
  # test at a time (some tests use fixed scratch paths); then the timing tests,
  # alone.
  ctest --test-dir "$ci_dir" --output-on-failure --no-tests=error -LE 'timing|package|soak'
  timing_tests=$(ctest --test-dir "$ci_dir" -N -L timing)
  if [[ $timing_tests =~ Total\ Tests:\ [1-9] ]]; then
    ctest --test-dir "$ci_dir" --output-on-failure -L timing
  fi
  stage_done
fi

if wanted docs; then
  # The Doxygen API reference of the public headers; a documentation error fails
  # (WARN_AS_ERROR, cmake/PkmApiDocs.cmake).
  stage docs
  cmake --preset ci -B "$ci_dir" >/dev/null
  cmake --build "$ci_dir" --target docs
  echo "API reference: $ci_dir/docs/api/html/index.html"
  stage_done
fi

if wanted asan; then
  stage asan
  cmake --preset asan -B "$asan_dir"
  cmake --build "$asan_dir" -j"$jobs"
  ASAN_OPTIONS=detect_leaks=1:strict_string_checks=1 \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir "$asan_dir" --output-on-failure --no-tests=error -L unit
  stage_done
fi

if wanted firmware; then
  stage firmware
  cmake --preset firmware -B "$firmware_dir"
  cmake --build "$firmware_dir" -j"$jobs" --target pkm_core_firmware_check all_verify_interface_header_sets
  ctest --test-dir "$firmware_dir" --output-on-failure --no-tests=error
  stage_done
fi

if wanted firmware-qemu; then
  stage firmware-qemu
  PKM_BUILD_DIR_PREFIX=$build_prefix PKM_JOBS=$jobs PKM_FW_PKM=$ci_dir/apps/pkm \
    bash "$repo/scripts/firmware-qemu.sh"
  stage_done
fi

if wanted fuzz; then
  stage fuzz
  PKM_FUZZ_BUILD_DIR=$fuzz_dir PKM_JOBS=$jobs bash "$repo/scripts/fuzz.sh"
  stage_done
fi

if wanted package; then
  stage package
  bash "$repo/scripts/check-package.sh" "$ci_dir"
  bash "$repo/scripts/check-package.sh" "$firmware_dir"
  stage_done
fi

echo
printf '%s\n' "${timings[@]}"
printf 'test.sh: passed (stages:%s) in %d s\n' "${stages% }" $((SECONDS - t_start))

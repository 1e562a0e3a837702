#!/usr/bin/env bash
# Builds the libFuzzer targets (preset `fuzz`, clang-14) and runs each for
# PKM_FUZZ_SECONDS seconds; prints every target's executions and fails on any
# finding (a crash, a sanitizer report, a broken property, a timeout, a leak,
# an out-of-memory). docs/robustness.md, "Fuzzing".
#
#   scripts/fuzz.sh                        # the CI run: 9 targets × 8 s
#   PKM_FUZZ_SECONDS=3600 scripts/fuzz.sh  # the long run: an hour each
#   scripts/fuzz.sh fuzz_csv fuzz_urdf     # only these targets
#
# Each target starts from its seed corpus fuzz/corpus/<target>/ (read only)
# and from what earlier runs found, kept in <build>/corpus/<target>/ (new
# inputs go there). A finding is written to <build>/findings/<target>/
# (crash-*, timeout-*, leak-*, oom-*); reproduce it with
#   <build>/fuzz/<target> <build>/findings/<target>/crash-…
# Environment: PKM_FUZZ_SECONDS (per target, default 8), PKM_JOBS (build
# parallelism, default 2), PKM_FUZZ_BUILD_DIR (default <repo>/build-fuzz).
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$repo"
seconds=${PKM_FUZZ_SECONDS:-8}
jobs=${PKM_JOBS:-2}
build=${PKM_FUZZ_BUILD_DIR:-$repo/build-fuzz}
all_targets=(fuzz_robot_yaml fuzz_urdf fuzz_csv fuzz_run_file fuzz_bus_file fuzz_eds fuzz_socketcand_codec
             fuzz_sdo_client fuzz_cia402_status)
if [[ $# -gt 0 ]]; then targets=("$@"); else targets=("${all_targets[@]}"); fi

# The longest input per target: the text targets get twice their largest
# shipped file; the frame-level targets need only a few dozen frames.
# fuzz_csv's bound keeps clear of the known quadratic header parsing (issue
# #18: thousands of columns) until that is fixed.
max_len_of() {
  case $1 in
    fuzz_urdf) echo 16384 ;;
    fuzz_eds) echo 24576 ;;
    fuzz_robot_yaml | fuzz_run_file | fuzz_bus_file | fuzz_csv) echo 8192 ;;
    *) echo 1024 ;;
  esac
}

t0=$SECONDS
cmake --preset fuzz -B "$build" >/dev/null
cmake --build "$build" -j"$jobs" --target "${targets[@]}"
echo "fuzz.sh: build $((SECONDS - t0)) s"

failed=()
summary=()
for target in "${targets[@]}"; do
  corpus=$build/corpus/$target
  findings=$build/findings/$target
  mkdir -p "$corpus" "$findings"
  args=(-max_total_time="$seconds" -max_len="$(max_len_of "$target")" -timeout=10 -rss_limit_mb=2048
        -print_final_stats=1 -artifact_prefix="$findings/")
  if [[ -f fuzz/$target.dict ]]; then args+=(-dict="fuzz/$target.dict"); fi
  log=$build/findings/$target.log
  t=$SECONDS
  rc=0
  # ASan/UBSan: stop at the first report, with a stack; libFuzzer exits non-zero.
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:strict_string_checks=1 \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$build/fuzz/$target" "${args[@]}" "$corpus" "fuzz/corpus/$target" >"$log" 2>&1 || rc=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  line=$(printf 'fuzz.sh: %-22s %10s execs in %3d s' "$target" "${execs:-?}" $((SECONDS - t)))
  if [[ $rc -ne 0 ]]; then
    line+="  FINDING (exit $rc): $(ls -t "$findings" | head -n 1) — log $log"
    failed+=("$target")
    grep -E 'ERROR|SUMMARY|runtime error|deadly|Test unit written' "$log" | head -n 8 >&2 || true
  fi
  summary+=("$line")
  echo "$line"
done

echo
printf '%s\n' "${summary[@]}"
if [[ ${#failed[@]} -ne 0 ]]; then
  echo "fuzz.sh: findings in ${failed[*]} (reproduce: $build/fuzz/<target> <file in $build/findings/<target>/>)" >&2
  exit 1
fi
echo "fuzz.sh: no findings in ${#targets[@]} targets, $((SECONDS - t0)) s"

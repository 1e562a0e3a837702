#!/usr/bin/env bash
# pkmcore demo: installs what is missing (Debian 12, apt), builds the `pkm`
# command-line tool (Release, Ninja, preset `release`, build/) and runs the
# main job, then prints where its outputs are.
#
#   scripts/demo.sh
# Environment: PKM_DEMO_BUILD_DIR (default build/).
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$repo"

# The main job, run as build/apps/pkm "${main_job[@]}" from the repository root:
# the sliding-mode run of huang2025 (Huang 2025 §4, feedback linearisation +
# sliding mode on the IDA-simulated plant) in real time at 1 kHz, with its
# summary (tracking error, settling, forces, loop timing) and tracking plot.
main_job=(run --config config/runs/huang2025-smc.yaml --realtime --out out/huang2025-smc.csv --plot out/huang2025-smc.png)

# shellcheck source=scripts/install-deps.sh
source "$repo/scripts/install-deps.sh"
pkm_install_deps

build_dir=${PKM_DEMO_BUILD_DIR:-build}
cmake --preset release -B "$build_dir"
cmake --build "$build_dir" --target pkm

mkdir -p out
echo "demo: $build_dir/apps/pkm ${main_job[*]}"
status=0
"$build_dir/apps/pkm" "${main_job[@]}" || status=$?
if [[ $status -ne 0 ]]; then
  # 1: the run ended in a safe stop (e.g. the watchdog saw the loop stall on a
  # busy machine); the summary above says why, and the outputs are still written.
  echo "demo: the run reported a problem (exit $status); see the summary above" >&2
fi

# Every file named by an output option of the job.
echo
echo "demo: done. Outputs:"
missing=0
for ((i = 0; i < ${#main_job[@]} - 1; ++i)); do
  case "${main_job[i]}" in
    --out | --plot)
      output=${main_job[i + 1]}
      [[ $output == /* ]] || output=$repo/$output
      if [[ -s "$output" ]]; then
        echo "  $output ($(du -h "$output" | cut -f1))"
      else
        echo "  $output: NOT WRITTEN" >&2
        missing=1
      fi
      ;;
  esac
done
[[ $missing -eq 0 ]] || exit 1
exit "$status"

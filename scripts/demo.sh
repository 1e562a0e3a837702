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

# The main job, run as build/apps/pkm "${main_job[@]}" from the repository root.
# Today: the workspace map of huang2025 (reachability and Jacobian conditioning
# over the α–β grid). This is the one line to change when the control loop lands.
main_job=(workspace --robot config/robots/huang2025.yaml --out out/huang2025-workspace.csv --plot out/huang2025-workspace.png)

# shellcheck source=scripts/install-deps.sh
source "$repo/scripts/install-deps.sh"
pkm_install_deps

build_dir=${PKM_DEMO_BUILD_DIR:-build}
cmake --preset release -B "$build_dir"
cmake --build "$build_dir" --target pkm

mkdir -p out
echo "demo: $build_dir/apps/pkm ${main_job[*]}"
"$build_dir/apps/pkm" "${main_job[@]}"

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
exit "$missing"

#!/usr/bin/env bash
# Reproduces Minh 2020 §5, Fig. 5–6 with the pkm CLI: computed-torque PD and PID on the
# linear delta with the controller on Model 1 and on Model 2 (the plant Model 1 with the
# paper's 20 % uncertainty and disturbance). Results: docs/results/minh2020-control.md
# (table), docs/results/minh2020-{pd,pid}[-model2][-error].png (per run), and
# docs/results/minh2020-model1-vs-model2-{error,force}.png (the two models overlaid).
#
#   scripts/reproduce-minh2020.sh [BUILD_DIR]     (default build; needs gnuplot)
# CSVs go to out/minh2020/ (not committed); each run's summary is printed.
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$repo"
build=${1:-build}
pkm="$build/apps/pkm"
[[ -x $pkm ]] || { echo "reproduce-minh2020: $pkm not built (cmake --build $build --target pkm)" >&2; exit 2; }
out=out/minh2020
pictures=docs/results
mkdir -p "$out" "$pictures"

for run in minh2020-pd minh2020-pid minh2020-pd-model2 minh2020-pid-model2; do
  "$pkm" run --config "config/runs/$run.yaml" --out "$out/$run.csv" --plot "$pictures/$run.png"
done

# Model 1 against Model 2: errors (plant truth − reference, mm) per axis for PD and PID,
# and the slider forces (N) for PD. One panel per quantity.
gnuplot <<GNUPLOT
set terminal pngcairo noenhanced size 1000,900
set datafile separator comma
set datafile columnheaders
set grid
set key top right
set xlabel 't (s)'
set output '$pictures/minh2020-model1-vs-model2-error.png'
set multiplot layout 3,1 title 'Minh 2020 circle: tracking error, controller on Model 1 vs Model 2 (plant Model 1, inertias x 1.2, disturbance d)'
do for [a in "x y z"] {
  set ylabel 'e_'.a.' (mm)'
  plot '$out/minh2020-pd.csv' u 1:(1000*(column(a.'_true')-column(a.'_ref'))) w l lw 1.5 t 'PD, Model 1', \
       '$out/minh2020-pd-model2.csv' u 1:(1000*(column(a.'_true')-column(a.'_ref'))) w l lw 1.5 t 'PD, Model 2', \
       '$out/minh2020-pid.csv' u 1:(1000*(column(a.'_true')-column(a.'_ref'))) w l dt 2 t 'PID, Model 1', \
       '$out/minh2020-pid-model2.csv' u 1:(1000*(column(a.'_true')-column(a.'_ref'))) w l dt 2 t 'PID, Model 2'
}
unset multiplot
set output '$pictures/minh2020-model1-vs-model2-force.png'
set multiplot layout 3,1 title 'Minh 2020 circle: slider forces, PD on Model 1 vs Model 2 (the 1 ms start-up kick clipped)'
set yrange [-15:15]
do for [i=1:3] {
  set ylabel sprintf('F%d (N)', i)
  plot '$out/minh2020-pd.csv' u 1:(column(sprintf('F%d', i))) w l lw 1.5 t 'PD, Model 1', \
       '$out/minh2020-pd-model2.csv' u 1:(column(sprintf('F%d', i))) w l lw 1.5 t 'PD, Model 2'
}
unset multiplot
GNUPLOT
echo "plots: $pictures/minh2020-model1-vs-model2-error.png, $pictures/minh2020-model1-vs-model2-force.png"

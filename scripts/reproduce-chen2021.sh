#!/usr/bin/env bash
# Reproduces Chen et al. 2021 §4.1 (Chen 2021) with the pkm CLI:
# inverse dynamics of the trajectory α = 0.3 sin(0.4πt), β = 0.3 cos(0.4πt),
# z = 0 (eq. (1)) over one period (5 s, 200 Hz) with payloads 30/40/50/60 kg at
# the platform centre, with and without joint friction; then, at 60 kg, the
# share of each joint type and of each friction law. Results:
# docs/results/chen2021-friction.md (numbers), docs/results/chen2021-*.png.
#
#   scripts/reproduce-chen2021.sh [BUILD_DIR]     (default build; needs gnuplot)
# CSVs go to out/chen2021/ (not committed); the summary is printed.
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$repo"
build=${1:-build}
pkm="$build/apps/pkm"
[[ -x $pkm ]] || { echo "reproduce-chen2021: $pkm not built (cmake --build $build --target pkm)" >&2; exit 2; }
out=out/chen2021
pictures=docs/results
mkdir -p "$out" "$pictures"
robot=config/robots/chen2021.yaml

"$pkm" traj --kind chen2021 --duration 5 --rate 200 --out "$out/trajectory.csv"
for m in 30 40 50 60; do
  "$pkm" id --robot "$robot" --in "$out/trajectory.csv" --payload "$m" --out "$out/friction-${m}kg.csv"
  "$pkm" id --robot "$robot" --in "$out/trajectory.csv" --payload "$m" --friction off --out "$out/nofriction-${m}kg.csv"
done

# Variants at 60 kg: one joint type with friction at a time, and each law in all
# three joints. Generated from chen2021.yaml: its friction section replaced.
variant() {  # name law joint...
  local name=$1 law=$2
  shift 2
  {
    sed '/^friction:/,$d' "$robot"
    echo "friction:"
    for joint in "$@"; do
      case $joint in
        prismatic) echo "  prismatic: {law: $law, mu: 0.05, viscous: 0.01, mu_static: 0.1, stribeck_velocity: 0.01}" ;;
        revolute) echo "  revolute: {law: $law, mu: 0.05, viscous: 0.01, mu_static: 0.1, stribeck_velocity: 0.01, radius: 0.010}" ;;
        spherical) echo "  spherical: {law: $law, mu: 0.05, viscous: 0.01, mu_static: 0.1, stribeck_velocity: 0.01, radius: 0.0125}" ;;
      esac
    done
  } >"$out/$name.yaml"
  "$pkm" id --robot "$out/$name.yaml" --in "$out/trajectory.csv" --payload 60 --out "$out/$name-60kg.csv"
}
variant only-P coulomb_viscous_static prismatic
variant only-R coulomb_viscous_static revolute
variant only-S coulomb_viscous_static spherical
variant all-coulomb coulomb prismatic revolute spherical
variant all-coulomb-viscous coulomb_viscous prismatic revolute spherical
variant only-P-coulomb coulomb prismatic
variant only-S-coulomb coulomb spherical
# Closer to eq. (35) (static friction only at rest): Stribeck velocity 0.3 mm/s instead of 10 mm/s.
sed 's/stribeck_velocity: 0.01/stribeck_velocity: 0.0003/g' "$robot" >"$out/stribeck-0.3mm.yaml"
"$pkm" id --robot "$out/stribeck-0.3mm.yaml" --in "$out/trajectory.csv" --payload 60 --out "$out/stribeck-0.3mm-60kg.csv"

# Relative difference of the drive forces with and without friction, per slider:
#   range  = max_t |F_fric − F_nofric| / max_t |F_nofric|
#   point  = max_t |F_fric − F_nofric| / |F_nofric|      (pointwise)
# plus the time of the pointwise maximum.
relative() {  # with without label
  awk -F, -v label="$3" '
    FNR == 1 { for (c = 1; c <= NF; ++c) col[$c] = c; next }
    NR == FNR { for (i = 1; i <= 3; ++i) on[FNR, i] = $col["F" i]; next }
    { for (i = 1; i <= 3; ++i) {
        d = on[FNR, i] - $col["F" i]; if (d < 0) d = -d
        f = $col["F" i]; if (f < 0) f = -f
        if (d > dmax[i]) dmax[i] = d
        if (f > fmax[i]) fmax[i] = f
        if (d / f > pmax[i]) { pmax[i] = d / f; tmax[i] = $col["t"] } } }
    END { printf "%-22s", label
          for (i = 1; i <= 3; ++i) printf "  F%d range %.3f %% point %.3f %% (t = %.3f s)", i, 100 * dmax[i] / fmax[i], 100 * pmax[i], tmax[i]
          printf "\n" }' "$1" "$2"
}
peak() {  # file label: max |friction| per joint type and max iterations
  awk -F, -v label="$2" '
    FNR == 1 { for (c = 1; c <= NF; ++c) col[$c] = c; next }
    { for (i = 1; i <= 3; ++i) for (j = 1; j <= 3; ++j) {
        split("fricP fricR fricS", names, " "); v = $col[names[j] i]; if (v < 0) v = -v
        if (v > m[j]) m[j] = v }
      if ($col["friction_iterations"] > it) it = $col["friction_iterations"]
      if ($col["friction_converged"] != 1) bad++
      for (i = 1; i <= 3; ++i) { f = $col["F" i]; if (!(i in lo) || f < lo[i]) lo[i] = f; if (!(i in hi) || f > hi[i]) hi[i] = f } }
    END { printf "%-22s max|fricP| %.3f N  max|fricR| %.4f N.m  max|fricS| %.4f N.m  iterations <= %d  not converged %d  F1 in [%.1f, %.1f] N\n",
            label, m[1], m[2], m[3], it, bad, lo[1], hi[1] }' "$1"
}

{
  echo "# Chen 2021 §4.1 with pkm (scripts/reproduce-chen2021.sh); F_fric vs F_nofric"
  for m in 30 40 50 60; do relative "$out/friction-${m}kg.csv" "$out/nofriction-${m}kg.csv" "${m} kg, all joints cvs"; done
  for v in only-P only-R only-S all-coulomb all-coulomb-viscous only-P-coulomb only-S-coulomb stribeck-0.3mm; do relative "$out/$v-60kg.csv" "$out/nofriction-60kg.csv" "60 kg, $v"; done
  echo "# friction peaks"
  for m in 30 40 50 60; do peak "$out/friction-${m}kg.csv" "${m} kg"; done
} | tee "$out/summary.txt"

# Pictures (gnuplot): friction per joint over time for each payload, and the
# drive forces with and without friction at 60 kg with their relative difference.
col() { head -1 "$1" | tr ',' '\n' | grep -nx "$2" | cut -d: -f1; }
f30="$out/friction-30kg.csv"
t=$(col "$f30" t)
joint_plot() {  # prefix title unit image
  local prefix=$1 title=$2 unit=$3 image=$4 script=""
  script+="set terminal pngcairo size 1500,450 font ',10'; set output '$image'; set datafile separator ',';"
  script+="set multiplot layout 1,3 title 'Chen 2021 trajectory (eq. (1)), chen2021.yaml: $title';"
  script+="set grid; set xlabel 't [s]'; set ylabel '$unit'; set key bottom right;"
  for i in 1 2 3; do
    local c
    c=$(col "$f30" "$prefix$i")
    script+="set title 'joint $i'; plot"
    for m in 30 40 50 60; do
      script+=" '$out/friction-${m}kg.csv' every ::1 using $t:$c with lines lw 1.5 title '$m kg',"
    done
    script=${script%,}";"
  done
  script+="unset multiplot"
  gnuplot -e "$script"
}
joint_plot fricP "guide friction force on slider i along +Z (signed)" "N" "$pictures/chen2021-friction-prismatic.png"
joint_plot fricR "hinge friction torque on rod i about its axis (signed)" "N m" "$pictures/chen2021-friction-revolute.png"
joint_plot fricS "ball friction couple magnitude on the platform from rod i" "N m" "$pictures/chen2021-friction-spherical.png"

on="$out/friction-60kg.csv"
off="$out/nofriction-60kg.csv"
paste -d, "$on" "$off" | awk -F, 'NR == 1 { n = NF / 2; for (c = 1; c <= n; ++c) col[$c] = c; print "t,F1,F2,F3,F1_nofric,F2_nofric,F3_nofric,dF1_pct,dF2_pct,dF3_pct"; next }
  { printf "%s", $col["t"]
    for (i = 1; i <= 3; ++i) printf ",%.17g", $col["F" i]
    for (i = 1; i <= 3; ++i) printf ",%.17g", $(n + col["F" i])
    for (i = 1; i <= 3; ++i) printf ",%.17g", 100 * ($col["F" i] - $(n + col["F" i])) / $(n + col["F" i])
    printf "\n" }' >"$out/drive-force-60kg.csv"
gnuplot -e "set terminal pngcairo size 1500,800 font ',10'; set output '$pictures/chen2021-drive-force-60kg.png';
  set datafile separator ','; set multiplot layout 2,3 title 'Chen 2021 trajectory, 60 kg payload: drive forces with and without friction (cf. paper Fig. 14)';
  set grid; set xlabel 't [s]';
  do for [i=1:3] { set title sprintf('slider %d', i); set ylabel 'F [N]'; set key top right;
    plot '$out/drive-force-60kg.csv' every ::1 using 1:(column(1+i)) with lines lw 1.5 title 'with friction',
         '' every ::1 using 1:(column(4+i)) with lines lw 1.5 dt 2 title 'without' };
  do for [i=1:3] { set title sprintf('slider %d: (F_{fric} - F_{nofric}) / F_{nofric}', i); set ylabel '[%]'; unset key;
    plot '$out/drive-force-60kg.csv' every ::1 using 1:(column(7+i)) with lines lw 1.5 };
  unset multiplot"
echo "reproduce-chen2021: pictures in $pictures/chen2021-*.png, CSVs and summary.txt in $out/"

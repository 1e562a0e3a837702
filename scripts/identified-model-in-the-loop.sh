#!/usr/bin/env bash
# Identified model in the loop (docs/identification.md §8): a plant that
# differs from the nominal robot file (config/robots/huang2025-actual.yaml:
# +30 % payload, ball-screw slider friction) is excited, logged, identified,
# and the identified file then drives the controller and its friction
# feed-forward; tracking before/after in a table.
#
#   pkm excite  → huang2025-excite.csv (the excitation trajectory)
#   pkm run     config/runs/huang2025-excite.yaml --out excite-log.csv
#               (computed torque on the nominal huang2025, plant huang2025-actual)
#   pkm identify --robot huang2025 --log excite-log.csv → huang2025-identified.yaml
#   pkm run     config/runs/huang2025-actual-ct.yaml, the controller's robot
#               the nominal file, then the identified file (same plant), and
#               the plant's own file (the floor a perfect model reaches)
#   → the table (RMS and max |truth − reference| per axis, t ≥ 0.5 s) on
#     stdout and in docs/results/identified-model-in-the-loop.md
#
# Usage: scripts/identified-model-in-the-loop.sh [--short] [PKM]
#   PKM        the pkm binary of a build (argument or env PKM; e.g. build/apps/pkm)
#   --short    a 6 s excitation instead of 20 s (the ctest variant)
#   WORK_DIR   env: where the logs and files go (default: a new temporary directory)
#   OUT_MD     env: the table's markdown file (default docs/results/identified-model-in-the-loop.md;
#              with --short, WORK_DIR/identified-model-in-the-loop.md)
set -euo pipefail

short=0
pkm="${PKM:-}"
for arg in "$@"; do
  case "$arg" in
    --short) short=1 ;;
    -h | --help) sed -n '2,26p' "$0"; exit 0 ;;
    *) pkm="$arg" ;;
  esac
done
if [[ -z "$pkm" || ! -x "$pkm" ]]; then
  echo "identified-model-in-the-loop: give the pkm binary (argument or env PKM), e.g. build/apps/pkm" >&2
  exit 2
fi
src="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
work="${WORK_DIR:-$(mktemp -d -t pkm-identified-loop.XXXXXX)}"
mkdir -p "$work"
if ((short)); then
  duration=6
  out_md="${OUT_MD:-$work/identified-model-in-the-loop.md}"
else
  duration=20
  out_md="${OUT_MD:-$src/docs/results/identified-model-in-the-loop.md}"
fi
robots="$src/config/robots"
nominal="$robots/huang2025.yaml"
identified="$work/huang2025-identified.yaml"

# A run file copied into the work directory with its robots as absolute paths
# (so any pkm binary finds them): $1 the run file, $2 the controller's robot, $3 the copy.
copy_run_file() {
  sed -e "s|^robot: huang2025\b.*|robot: $2|" \
      -e "s|^\(  robot: \)huang2025-actual\b|\1$robots/huang2025-actual.yaml|" "$1" >"$3"
}

echo "== 1. pkm excite ($duration s of a 10 s-period Fourier excitation)"
"$pkm" excite --robot "$nominal" --duration "$duration" --period 10 --iterations 100 --seed 1 \
  --out "$work/huang2025-excite.csv"

echo "== 2. pkm run: the nominal model's computed torque on the plant huang2025-actual, logged"
copy_run_file "$src/config/runs/huang2025-excite.yaml" "$nominal" "$work/huang2025-excite.yaml"
"$pkm" run --config "$work/huang2025-excite.yaml" --duration "$duration" --out "$work/excite-log.csv"

echo "== 3. pkm identify from the run log (slider Coulomb + viscous friction, the plant's law)"
"$pkm" identify --robot "$nominal" --log "$work/excite-log.csv" --friction viscous --out "$identified" \
  | tee "$work/identify.txt"

echo "== 4. pkm run: tracking (52) with the nominal, the identified and the plant's file as the controller's robot"
for which in nominal identified plant; do
  case "$which" in
    nominal) robot="$nominal" ;;
    identified) robot="$identified" ;;
    plant) robot="$robots/huang2025-actual.yaml" ;;
  esac
  copy_run_file "$src/config/runs/huang2025-actual-ct.yaml" "$robot" "$work/track-$which.yaml"
  "$pkm" run --config "$work/track-$which.yaml" --out "$work/track-$which.csv" >"$work/track-$which.txt"
done

# RMS and max |<axis>_true − <axis>_ref| over t ≥ 0.5 s of a pkm run log: "rms_z max_z rms_a max_a rms_b max_b".
errors() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) c[$i] = i; next }
    $c["t"] >= 0.5 {
      n++
      split("z alpha beta", ax, " ")
      for (k = 1; k <= 3; ++k) {
        e = $c[ax[k] "_true"] - $c[ax[k] "_ref"]; if (e < 0) e = -e
        ss[k] += e * e; if (e > mx[k]) mx[k] = e
      }
    }
    END { for (k = 1; k <= 3; ++k) printf "%.6g %.6g ", sqrt(ss[k] / n), mx[k]; print "" }' "$1"
}
read -r nz_rms nz_max na_rms na_max nb_rms nb_max < <(errors "$work/track-nominal.csv")
read -r iz_rms iz_max ia_rms ia_max ib_rms ib_max < <(errors "$work/track-identified.csv")
read -r pz_rms pz_max pa_rms pa_max pb_rms pb_max < <(errors "$work/track-plant.csv")
micro() { awk -v a="$1" 'BEGIN { printf "%.3g", a * 1e6 }'; }

# A value of the identified file, 4 digits: $1 the section, $2 the key (first match below the section).
value() {
  awk -v s="$1:" -v k="$2" '$1 == s { f = 1; next }
    f && $0 ~ "^  " k ": " { sub("^  " k ": ", ""); printf "%.4g", $0; exit }' "$identified"
}
prismatic() { grep -o "$1: [^,}]*" <<<"$(grep '^  prismatic:' "$identified")" | head -1 | awk '{ printf "%.4g", $2 }'; }
# A base parameter's identified value from pkm identify's report (the column after "initial").
base() { awk -v n="$1" 'index($0, "  " n " ") == 1 { printf "%.4g", $(NF - 3); exit }' "$work/identify.txt"; }

table="$(
  cat <<EOF
# Identified model in the loop (huang2025)

Generated by \`scripts/identified-model-in-the-loop.sh\`$( ((short)) && echo " --short") on $(date -u +%Y-%m-%d)
(docs/identification.md §8). Plant: \`config/robots/huang2025-actual.yaml\` (huang2025 with
+1.245 kg payload, +30 % of the platform mass, and slider friction 6 N tanh(ḣ/1 mm/s) + 40 N·s/m ḣ,
ASSUMED values), RK4, encoder noise 0.5 counts. Excitation: \`pkm excite\`, ${duration} s, tracked by
computed torque on the nominal model (\`config/runs/huang2025-excite.yaml\`), logged at 1 kHz,
identified with \`pkm identify --friction viscous\` from the nominal file.

Tracking: computed torque (kp 2500, kd 100) with friction feed-forward on Huang 2025 eq. (52),
started on the reference (\`config/runs/huang2025-actual-ct.yaml\`), |truth − reference| over
t ≥ 0.5 s; the controller's robot is the nominal \`huang2025.yaml\`, then the identified file, then
the plant's own file.

| axis | nominal RMS | nominal max | identified RMS | identified max | plant's file RMS | plant's file max |
|---|---|---|---|---|---|---|
| z (µm) | $(micro "$nz_rms") | $(micro "$nz_max") | $(micro "$iz_rms") | $(micro "$iz_max") | $(micro "$pz_rms") | $(micro "$pz_max") |
| α (µrad) | $(micro "$na_rms") | $(micro "$na_max") | $(micro "$ia_rms") | $(micro "$ia_max") | $(micro "$pa_rms") | $(micro "$pa_max") |
| β (µrad) | $(micro "$nb_rms") | $(micro "$nb_max") | $(micro "$ib_rms") | $(micro "$ib_max") | $(micro "$pb_rms") | $(micro "$pb_max") |

The last two columns are the floor: the controller on the plant's own file (huang2025-actual, a
perfect model); its z error is the α–β velocity estimate lagging the accelerating reference
(z̈ = 0.1 m/s², bias ≈ z̈·2/ω at ω = 300 rad/s, times kd/kp: ≈ 27 µm), not the model.

Identified (the plant's value in brackets): platform.m + 3 rod.m + 3 slider.m $(base "platform.m + 3 rod.m + 3 slider.m") kg
(7.822 + 1.245 payload = 9.067: a payload on the platform is a change of base parameters, not
separable from the platform's own), rotor inertia $(value actuator rotor_inertia) kg·m² (0), slider
Coulomb $(prismatic coulomb) N (6), viscous $(prismatic viscous) N·s/m (40), smoothing velocity
$(prismatic smoothing_velocity) m/s (0.001). Between the identified file and the floor in α and β: the base
parameters this excitation sees weakly (platform.hz, Ixz, Iyz, Izz + …: not identifiable,
σ/|value| > 30 %, in pkm identify's report), which the 45° tilt of (52) needs and the excitation
(±0.2 rad about the central pose) hardly reaches; not isolated further.
EOF
)"
echo
echo "$table"
mkdir -p "$(dirname "$out_md")"
echo "$table" >"$out_md"
echo
echo "table: $out_md; logs and files: $work"

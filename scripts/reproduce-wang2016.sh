#!/usr/bin/env bash
# Reproduces the inertia-coupling maps of Wang, Wu, Wang, Liu 2016 §3.2 (seed
# Wang 2016, Fig. 4–7) with the pkm CLI on config/robots/wang2016.yaml: ICI
# along α (β = 0, Z = 1.2 m), along β (α = 0, Z = 1.2 m), along Z (α = β = 0)
# and over the α–β grid (±45°, Z = 1.2 m), and the two values the paper quotes
# (ICI₃ at α = β = 0 and at α = 20°, β = 0). Results:
# docs/results/wang2016-ici.md (numbers), docs/results/wang2016-*.png.
#
#   scripts/reproduce-wang2016.sh [BUILD_DIR]     (default build; needs gnuplot)
# CSVs go to out/wang2016/ (not committed); the summary is printed.
set -euo pipefail

repo=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$repo"
build=${1:-build}
pkm="$build/apps/pkm"
[[ -x $pkm ]] || { echo "reproduce-wang2016: $pkm not built (cmake --build $build --target pkm)" >&2; exit 2; }
out=out/wang2016
pictures=docs/results
mkdir -p "$out" "$pictures"
robot=config/robots/wang2016.yaml

# Fig. 4: along α; Fig. 5: along β; Fig. 6: along Z; Fig. 7: the α–β grid.
"$pkm" ici --robot "$robot" --alpha -45deg:45deg:181 --beta 0:0:1 --z 1.2:1.2:1 \
  --out "$out/along-alpha.csv" --plot "$pictures/wang2016-ici-alpha.png"
"$pkm" ici --robot "$robot" --alpha 0:0:1 --beta -45deg:45deg:181 --z 1.2:1.2:1 \
  --out "$out/along-beta.csv" --plot "$pictures/wang2016-ici-beta.png"
"$pkm" ici --robot "$robot" --alpha 0:0:1 --beta 0:0:1 --z 1.2:1.4:41 \
  --out "$out/along-z.csv" --plot "$pictures/wang2016-ici-z.png"
"$pkm" ici --robot "$robot" --alpha -45deg:45deg:91 --beta -45deg:45deg:91 --z 1.2:1.2:1 \
  --out "$out/alpha-beta.csv" --plot "$pictures/wang2016-ici-map.png"
# The paper's two quoted poses, and a fine grid around the centre for the minimum.
"$pkm" ici --robot "$robot" --alpha 0deg:20deg:2 --beta 0:0:1 --z 1.2:1.2:1 --out "$out/quoted.csv"
"$pkm" ici --robot "$robot" --alpha -3deg:3deg:121 --beta -3deg:3deg:121 --z 1.2:1.2:1 --out "$out/centre.csv"

{
  echo "# Wang 2016 ICI with pkm (scripts/reproduce-wang2016.sh), kg.m"
  awk -F, 'NR > 1 { printf "alpha = %5.1f deg, beta = 0: ICI1 %.5f  ICI2 %.5f  ICI3 %.5f\n", $1 * 180 / 3.141592653589793, $4, $5, $6 }' "$out/quoted.csv"
  for f in along-alpha along-beta along-z alpha-beta centre; do
    awk -F, -v name="$f" 'NR > 1 && $7 == 1 { for (k = 4; k <= 6; ++k) {
          if (!(k in lo) || $k < lo[k]) { lo[k] = $k; a[k] = $1; b[k] = $2; z[k] = $3 }
          if (!(k in hi) || $k > hi[k]) hi[k] = $k } ; n++ }
        NR > 1 && $7 != 1 { bad++ }
        END { for (k = 4; k <= 6; ++k) printf "%-12s ICI%d min %.5f at (alpha %.2f deg, beta %.2f deg, z %.3f m), max %.5f\n", name, k - 3, lo[k], a[k] * 180 / 3.141592653589793, b[k] * 180 / 3.141592653589793, z[k], hi[k]
              printf "%-12s %d reachable, %d unreachable\n", name, n, bad }' "$out/$f.csv"
  done
  # Symmetries (docs/paper-readings.md §4): along α, ICI2 = ICI3? along β, ICI1 > ICI2 = ICI3?
  awk -F, 'NR > 1 { d = $5 - $6; if (d < 0) d = -d; if (d > m) m = d; if ($2 == 0 && ($5 > $4 || $6 > $4)) c23++; if ($5 <= $4 && $6 <= $4) c1++ }
    END { printf "along alpha: max |ICI2 - ICI3| = %.3g; rows with max(ICI2, ICI3) > ICI1: %d, with ICI1 >= both: %d\n", m, c23, c1 }' "$out/along-alpha.csv"
  awk -F, 'NR > 1 { d = $5 - $6; if (d < 0) d = -d; if (d > m) m = d; if ($4 > $5) c++; else { nb++; if (!lo_set || $2 < lo) { lo = $2; lo_set = 1 } if ($2 > hi) hi = $2 } }
    END { printf "along beta: max |ICI2 - ICI3| = %.3g; rows with ICI1 > ICI2: %d, ICI1 <= ICI2: %d (beta from %.2f to %.2f deg)\n", m, c, nb, lo * 180 / 3.141592653589793, hi * 180 / 3.141592653589793 }' "$out/along-beta.csv"
  awk -F, 'NR == 2 { for (k = 4; k <= 6; ++k) first[k] = $k } NR > 1 { for (k = 4; k <= 6; ++k) { d = $k - first[k]; if (d < 0) d = -d; if (d > m) m = d } }
    END { printf "along Z: max change of any ICI over Z in [1.2, 1.4] m = %.3g kg.m\n", m }' "$out/along-z.csv"
} | tee "$out/summary.txt"
# The plot helpers leave their gnuplot script and data beside each image: keep only the PNGs.
rm -f "$pictures"/wang2016-ici-*.gp "$pictures"/wang2016-ici-*.dat
echo "reproduce-wang2016: pictures in $pictures/wang2016-*.png, CSVs and summary.txt in $out/"

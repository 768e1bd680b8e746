#!/usr/bin/env bash
# The observables for each reading of the station-keeping study: the first maneuver's
# epoch, the month's count and total delta-V at the two published Table 3 rows (20 km +-10 km,
# 50 km +-5 km), each reading a change of the LP165P 165x165 preset (song2019-table3-lp165p.toml)
# through its keys, from a base frame: by default the former default frame (the preset's frame
# line is set back to moon_equator_epoch first, which is how the first table of
# docs/station-keeping.md was measured); `--frame moon_equator_j2000` starts from the presets'
# frame (the trigger and goal readings' table). `--gravity grgm900c.cof --degree 360` flies
# another field. Prints a Markdown table. The two rows of a reading run in parallel, one thread
# each (about 35 s a reading on 2 cores with LP165P).
# Usage: bench/station_keeping/hypotheses.sh [--bin build/bin/perilune] [--preset P.toml] [--only PATTERN]
#                                            [--frame FRAME] [--gravity MODEL --degree N]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
bin="$root/build/bin/perilune"
preset="$root/campaigns/presets/song2019-table3-lp165p.toml"
only=""
frame="moon_equator_epoch"
gravity=""
degree=""
while [ $# -gt 0 ]; do
  case "$1" in
    --bin) bin="$2"; shift 2 ;;
    --preset) preset="$2"; shift 2 ;;
    --only) only="$2"; shift 2 ;;
    --frame) frame="$2"; shift 2 ;;
    --gravity) gravity="$2"; shift 2 ;;
    --degree) degree="$2"; shift 2 ;;
    *) echo "usage: $0 [--bin BIN] [--preset P.toml] [--only PATTERN] [--frame FRAME] [--gravity MODEL --degree N]" >&2; exit 2 ;;
  esac
done
. "$root/tools/python_env.sh"
py=$(perilune_python "h5py numpy")
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# reading name | sed expressions applied to the preset (the grid is replaced by one row; @BAND@
# is the row's half band)
readings=(
  "baseline: frame $frame, RAAN 0, osculating apsis prediction, R 1737.4 km, 30 d|"
  "H1: ICRF axes (i from the ICRF pole)|s/^frame = \"moon_equator_epoch\"/frame = \"icrf\"/"
  "H1: J2000 lunar equator, IAU node (frame moon_equator_j2000)|s/^frame = \"moon_equator_epoch\"/frame = \"moon_equator_j2000\"/"
  "H1: body-fixed axes of the epoch (frame moon_fixed_epoch)|s/^frame = \"moon_equator_epoch\"/frame = \"moon_fixed_epoch\"/"
  "H1: node 90 deg (lunar equator of epoch)|s/^i_deg = 90.0/i_deg = 90.0\nraan_deg = 90.0/"
  "H1: node 180 deg|s/^i_deg = 90.0/i_deg = 90.0\nraan_deg = 180.0/"
  "H1: node 270 deg|s/^i_deg = 90.0/i_deg = 90.0\nraan_deg = 270.0/"
  "H2: propagated apsis prediction|s/^prediction = \"osculating\"/prediction = \"propagate\"/"
  "H2: mean apsis altitudes (osculating averaged over the coming period)|s/^prediction = \"osculating\"/prediction = \"mean\"/"
  "H2: trigger on the altitude reached at the located apsis|s/^prediction = \"osculating\"/trigger = \"reached\"/"
  "H3: goal the crossed band edge (h_ref -+ band)|s/^prediction = \"osculating\"/goal_offset_km = -@BAND@/"
  "H3: goal the far band edge (h_ref +- band)|s/^prediction = \"osculating\"/goal_offset_km = @BAND@/"
  "H4: altitudes above 1738.0 km|s/^altitude_radius_km = 1737.4/altitude_radius_km = 1738.0/"
  "H4: a 31-day month|s/^max_days = 30.0/max_days = 31.0/"
)
row() {  # TOML OUT h_ref band
  sed -e '/^\[grid\]/,/^$/d' -e "s/^h_ref_km = .*/h_ref_km = $3/" -e "s/^band_km = .*/band_km = $4/" -e "s/@BAND@/$4/" "$1" > "$2.toml"
  "$bin" run "$2.toml" --out "$2.h5" --threads 1 --progress none > /dev/null 2> "$2.log"
}
echo "| reading | 20 +-10: first (d) | count | total m/s | 50 +-5: first (d) | count | total m/s |"
echo "|---|---|---|---|---|---|---|"
echo "| published (Song et al. 2019, GL0660B 660x660) | 3.0029 | 17 | 43.30 | 0.888 | 36 | 47.63 |"
k=0
for r in "${readings[@]}"; do
  name=${r%%|*}; expr=${r#*|}
  if [ -n "$only" ] && ! echo "$name" | grep -q -- "$only"; then continue; fi
  k=$((k + 1))
  base="$work/r$k"
  sed -e "s/^frame = .*/frame = \"$frame\"/" "$preset" > "$base.from.toml"
  if [ -n "$gravity" ]; then
    sed -i -e "s/^model = \"LP165P\"/model = \"$gravity\"/" -e "s/^degree = 165/degree = $degree/" "$base.from.toml"
  fi
  if [ -n "$expr" ]; then sed -e "$expr" "$base.from.toml" > "$base.toml"; else cp "$base.from.toml" "$base.toml"; fi
  row "$base.toml" "$base-20" 20.0 10.0 &
  row "$base.toml" "$base-50" 50.0 5.0 &
  wait
  "$py" - "$name" "$base-20.h5" "$base-50.h5" <<'PY'
import sys, h5py
cells = []
for path in sys.argv[2:]:
    with h5py.File(path, "r") as f:
        r = f["results"]
        cells += [f"{r['first_maneuver_days'][0]:.3f}", f"{int(r['maneuver_count'][0])}", f"{r['total_delta_v_mps'][0]:.2f}"]
print(f"| {sys.argv[1]} | " + " | ".join(cells) + " |")
PY
done

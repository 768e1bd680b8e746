#!/usr/bin/env bash
# The whole Liu et al. (2022) study at full fidelity, from an empty surrogate cache: every map's
# fast preset run in turn on this machine, one table (map, samples, wall, core-seconds) and the
# total wall time, surrogate builds included (they happen inside the first run of each band).
#
# Usage: bench/study/whole_study.sh [--bin PERILUNE] [--quick] [--method M] [--step S] [--threads N] [--keep DIR] [--only LABELS]
#   --quick      the -quick companions (coarse grids, degree 8, 3 days: seconds; what CI runs)
#   --method M   fly the maintained maps with [integrator] method = M instead of the presets'
#                (e.g. rkf78, the reference, or stormer_thrust); --step S sets its step_s
#   --threads N  default: every core
#   --keep DIR   keep the results files there (default: a temporary directory, removed)
#   --only LABELS  only the maps whose label is in the comma-separated list (e.g. "Fig. 11,Fig. 14");
#                the total is then of those maps (their surrogate builds included), not the study
# Core-seconds are the sum of the files' per-sample wall_seconds; wall includes set-up and
# surrogate builds. Run it alone on the machine for figures worth quoting.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
bin="$root/build/bin/perilune"
py=/usr/bin/python3
quick=0 method="" step="" threads=$(nproc) keep="" only=""
while [ $# -gt 0 ]; do
  case "$1" in
    --bin) bin="$2"; shift 2 ;;
    --quick) quick=1; shift ;;
    --method) method="$2"; shift 2 ;;
    --step) step="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    --keep) keep="$2"; shift 2 ;;
    --only) only="$2"; shift 2 ;;
    *) echo "error: unknown option '$1' (valid: --bin PERILUNE, --quick, --method M, --step S, --threads N, --keep DIR, --only LABELS)" >&2; exit 2 ;;
  esac
done
[ -x "$bin" ] || { echo "error: $bin not found; run scripts/build first" >&2; exit 2; }
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
out="${keep:-$work/results}"; mkdir -p "$out"
export PERILUNE_CACHE="$work/cache"   # empty: the builds are part of the total
p="$root/campaigns/presets"
if [ "$quick" = 1 ]; then
  maps=("Fig. 2:liu2022-fig2-uncontrolled-map-quick" "Fig. 11:liu2022-fig11-inclination-scan-quick"
        "Figs. 13-14:liu2022-fig13-14-lifetime-maps-quick" "Figs. 15-18:liu2022-fig15-18-lower-orbits-quick")
else
  maps=("Fig. 2:liu2022-fig2-uncontrolled-map-fast" "Fig. 11:liu2022-fig11-inclination-scan-fast"
        "Fig. 13:liu2022-fig13-lifetime-map-10mN-fast" "Fig. 14:liu2022-fig14-lifetime-map-20mN-fast"
        "Figs. 15-18:liu2022-fig15-18-lower-orbits-fast")
fi
printf '%-12s %-44s %8s %10s %10s\n' map preset samples "wall [s]" "core-s"
total_wall=0 total_core=0
for entry in "${maps[@]}"; do
  label="${entry%%:*}" name="${entry#*:}"
  if [ -n "$only" ] && [[ ",$only," != *",$label,"* ]]; then continue; fi
  preset="$p/$name.toml"
  # The uncontrolled map keeps its own method ("stormer"): the override is for thrust arcs.
  if [ -n "$method" ] && grep -q '^law = "liu2022"' "$preset"; then
    sed "s/^method = .*/method = \"$method\"/" "$preset" > "$work/$name.toml"
    if [ -n "$step" ]; then
      if grep -q '^step_s = ' "$work/$name.toml"; then sed -i "s/^step_s = .*/step_s = $step/" "$work/$name.toml"
      else sed -i "s/^method = .*/&\nstep_s = $step/" "$work/$name.toml"; fi
    fi
    preset="$work/$name.toml"
  fi
  t0=$(date +%s.%N)
  "$bin" run "$preset" --out "$out/$name.h5" --threads "$threads" --progress none --overwrite > "$work/run.log" 2>&1 \
    || { echo "error: $name failed:" >&2; tail -5 "$work/run.log" >&2; exit 1; }
  t1=$(date +%s.%N)
  read -r n core < <("$py" -c "import h5py,sys; r=h5py.File(sys.argv[1],'r')['results']; w=r['wall_seconds'][()]; print(len(w), w.sum())" "$out/$name.h5")
  wall=$("$py" -c "print($t1 - $t0)")
  printf '%-12s %-44s %8d %10.1f %10.1f\n' "$label" "$name" "$n" "$wall" "$core"
  total_wall=$("$py" -c "print($total_wall + $wall)")
  total_core=$("$py" -c "print($total_core + $core)")
done
printf '%-12s %-44s %8s %10.1f %10.1f\n' total "(${threads} threads${method:+, method $method}${step:+ $step s})" "" "$total_wall" "$total_core"

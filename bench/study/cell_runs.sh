#!/usr/bin/env bash
# One cell of a map preset flown with several integrator settings, one thread each, one row per
# setting: how a result converges with the step (or the tolerance, or the largest step), and
# whether two methods converge to the same value (docs/validation.md: the RKF7(8) reference's
# switching at its long steps).
#
# Usage: bench/study/cell_runs.sh [--bin PERILUNE] PRESET [KEY=VALUE ...] -- SETTING [SETTING ...]
#   KEY=VALUE  overrides the first line "KEY = ..." of the preset (i_deg, raan_deg, a_km, max_days)
#   SETTING    the [integrator] section's lines, separated by ';', e.g.
#              'method = "stormer_thrust"; step_s = 15.0'  'method = "rkf78"; tolerance = 1e-10; max_step_s = 20.0'
# e.g. bench/study/cell_runs.sh campaigns/presets/liu2022-fig14-subset-fast.toml i_deg=89.0 raan_deg=0.0 -- \
#        'method = "rkf78"; tolerance = 1e-10' 'method = "rkf78"; tolerance = 1e-10; max_step_s = 20.0' \
#        'method = "stormer_thrust"; step_s = 12.0' 'method = "stormer_thrust"; step_s = 15.0'
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
bin="$root/build/bin/perilune"
py=/usr/bin/python3
if [ "${1:-}" = "--bin" ]; then bin="$2"; shift 2; fi
usage="usage: cell_runs.sh [--bin PERILUNE] PRESET [KEY=VALUE ...] -- SETTING [SETTING ...]"
preset="${1:?$usage}"; shift
overrides=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do overrides+=("$1"); shift; done
[ "${1:-}" = "--" ] && [ $# -ge 2 ] || { echo "error: no settings after '--' ($usage)" >&2; exit 2; }
shift
[ -x "$bin" ] || { echo "error: $bin not found; run scripts/build first" >&2; exit 2; }
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
source "$root/bench/profile/cell_toml.sh"
cell_toml "$preset" "$dir/cell.toml" "${overrides[@]}" || exit 2
grep -q '^\[integrator\]' "$dir/cell.toml" || { echo "error: $preset has no [integrator] section" >&2; exit 2; }
printf '%-64s %-13s %16s %14s %10s %8s\n' setting status maintenance_days lifetime_days burn_count wall_s
for setting in "$@"; do
  # The [integrator] section's body replaced by the setting's lines.
  awk -v lines="$setting" '
    /^\[integrator\]/ { print; n = split(lines, l, /; */); for (k = 1; k <= n; ++k) print l[k]; skip = 1; next }
    /^\[/ { skip = 0 }
    !skip' "$dir/cell.toml" > "$dir/run.toml"
  "$bin" run "$dir/run.toml" --out "$dir/run.h5" --overwrite --threads 1 --progress none > "$dir/run.log" 2>&1 ||
    { echo "error: the run with '$setting' failed:" >&2; cat "$dir/run.log" >&2; exit 1; }
  "$py" - "$dir/run.h5" "$setting" <<'PY'
import sys, h5py
f = h5py.File(sys.argv[1], "r"); r = f["results"]
names = {v: k for k, v in h5py.check_enum_dtype(r["status"].dtype).items()}  # the file's own enum
status = names.get(int(r["status"][0]), str(int(r["status"][0])))
burns = int(r["burn_count"][0]) if "burn_count" in r else -1
print(f'{sys.argv[2]:<64} {status:<13} {r["maintenance_days"][0]:16.4f} {r["lifetime_days"][0]:14.4f} {burns:10d} {r["wall_seconds"][0]:8.3f}')
PY
done

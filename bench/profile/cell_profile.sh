#!/usr/bin/env bash
# Where a full-fidelity map sample spends its time: one cell of a map preset (its [grid] dropped,
# top-level keys of the base orbit overridden), flown alone on one thread and profiled with perf
# (Debian's linux-perf) after the set-up, flat profile by symbol.
# Usage: bench/profile/cell_profile.sh [--bin PERILUNE] PRESET [KEY=VALUE ...]
#   e.g. bench/profile/cell_profile.sh campaigns/presets/liu2022-fig13-lifetime-map-10mN-fast.toml i_deg=50.0
#        bench/profile/cell_profile.sh campaigns/presets/liu2022-fig15-18-lower-orbits-fast.toml a_km=1748.0 i_deg=50.0
# KEY matches the first line "KEY = ..." of the preset (e.g. a_km, i_deg, raan_deg, thrust_mN,
# surrogate_altitude_km); the set-up (a surrogate read or build) is skipped by starting perf
# after its delay, PERF_DELAY_MS (default 4000); PERF_FREQ sets the sampling rate (default 499 Hz).
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
bin="$root/build/bin/perilune"
if [ "${1:-}" = "--bin" ]; then bin="$2"; shift 2; fi
preset="${1:?usage: cell_profile.sh [--bin PERILUNE] PRESET [KEY=VALUE ...]}"; shift
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
source "$root/bench/profile/cell_toml.sh"
cell_toml "$preset" "$dir/cell.toml" "$@" || exit 2
# The run's own output kept whole, so that a failing run shows its error instead of a profile.
perf record -D "${PERF_DELAY_MS:-4000}" -F "${PERF_FREQ:-499}" -o "$dir/perf.data" "$bin" run "$dir/cell.toml" --out "$dir/cell.h5" \
  --threads 1 --progress none > "$dir/run.log" 2>&1 || { cat "$dir/run.log" >&2; exit 1; }
grep -A1 "^sample " "$dir/run.log"
perf report -i "$dir/perf.data" --sort symbol --stdio 2> /dev/null | grep -v '^#' | grep -v '^$' | head -${PERF_LINES:-20} | cut -c1-110

#!/usr/bin/env bash
# Where a full-fidelity map sample spends its time: one Fig. 13 cell (10 mN, i = 50 deg,
# Omega = 240 deg, flown to 365 days through the cached 10-130 km surrogate), profiled with
# perf (Debian's linux-perf) after the 3 s set-up, flat profile by symbol.
# Usage: bench/profile/fig13_sample_profile.sh [PERILUNE_BINARY]
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
bin="${1:-$root/build/bin/perilune}"
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
preset="$root/campaigns/presets/liu2022-fig13-lifetime-map-10mN-fast.toml"
sed -n '/^\[grid\]/q;p' "$preset" | sed 's/^i_deg = 3.0/i_deg = 50.0/' > "$dir/cell.toml"
perf record -D 3000 -F 499 -o "$dir/perf.data" "$bin" run "$dir/cell.toml" --out "$dir/cell.h5" --threads 1 --progress none 2>&1 | grep "wall time"
perf report -i "$dir/perf.data" --sort symbol --stdio 2> /dev/null | grep -v '^#' | grep -v '^$' | head -20 | cut -c1-110

#!/usr/bin/env bash
# bench/study/method_ratio.sh on the maintained quick preset (2 days, degree 20) flown with
# stormer_thrust (15 s, flown at 20 s through --step) against its rkf78 copy: one pair, so the
# script's table, ratio and agreement lines are exercised in CI (the timings are printed, never
# checked).
set -euo pipefail
bin="$1"; root=$(cd "$(dirname "$0")/../.." && pwd)
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
sed 's/^method = .*/method = "stormer_thrust"\nstep_s = 15.0/' "$root/campaigns/presets/liu2022-maintained-quick.toml" > "$tmp/st.toml"
grep -q '^method = "stormer_thrust"' "$tmp/st.toml" || { echo "could not set the method in the copy" >&2; exit 1; }
bash "$root/bench/study/method_ratio.sh" --bin "$bin" --preset "$tmp/st.toml" --step 20.0 --pairs 1 --threads 1

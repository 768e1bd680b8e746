#!/usr/bin/env bash
# Parallel speed-up of a 40-sample maintained campaign (LP165P 50x50, 2 days each): the same
# campaign with --threads 1 and --threads N (default: all CPUs), in one run, reported as the
# ratio of wall times. Usage: bench/campaign_speedup.sh [N]
set -euo pipefail
cd "$(dirname "$0")/.."
bin=build/bin/perilune
n=${1:-$(nproc)}
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cat > "$dir/c.toml" <<'TOML'
[campaign]
name = "speedup-40"
max_days = 2.0
[orbit]
a_km = 1788.0
e = 0.0005
raan_deg = 240.0
[gravity]
degree = 50
[spacecraft]
thrust_mN = 20.0
[control]
law = "liu2022"
[grid]
"orbit.i_deg" = { start = 0.0, stop = 90.0, step = 10.0 }
"spacecraft.thrust_mN" = [10.0, 20.0, 30.0, 40.0]
[output]
trajectory_step_min = 60.0
TOML
t() { local s e; s=$(date +%s.%N); "$bin" run "$dir/c.toml" --out "$dir/$1.h5" --threads "$2" --progress none > /dev/null 2>&1; e=$(date +%s.%N); awk -v a="$s" -v b="$e" 'BEGIN { printf "%.3f", b - a }'; }
t1=$(t one 1)
tn=$(t many "$n")
awk -v a="$t1" -v b="$tn" -v n="$n" 'BEGIN { printf "40 samples: 1 thread %.2f s, %d threads %.2f s, speed-up %.3f, efficiency %.3f\n", a, n, b, a / b, a / b / n }' 

#!/usr/bin/env bash
# Two builds of perilune on one campaign, in interleaved pairs (alternating which goes first, so
# a neighbour's burst or a warm-up hits one pair, not one build): the A/B measurement for a change
# that should leave the results alone and move only the time. Prints per pair the core-seconds
# (sum of /results/wall_seconds) of each build and B's speed-up, then their median and range, and
# whether the two builds' last files agree to the bit (tests/python/results_digest.py: every
# dataset but the timing columns).
#
# Usage: bench/study/build_ab.sh BIN_A BIN_B PRESET [--pairs N] [--threads N]
#   e.g. cp build/bin/perilune /tmp/perilune.before; (change, rebuild);
#        bench/study/build_ab.sh /tmp/perilune.before build/bin/perilune campaigns/presets/liu2022-fig14-subset-fast.toml --pairs 4
# Run it alone on the machine for figures worth quoting.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
py=/usr/bin/python3
[ $# -ge 3 ] || { echo "usage: build_ab.sh BIN_A BIN_B PRESET [--pairs N] [--threads N]" >&2; exit 2; }
a="$1" b="$2" preset="$3"; shift 3
pairs=3 threads=$(nproc)
while [ $# -gt 0 ]; do
  case "$1" in
    --pairs) pairs="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    *) echo "error: unknown option '$1' (valid: --pairs N, --threads N)" >&2; exit 2 ;;
  esac
done
for x in "$a" "$b"; do [ -x "$x" ] || { echo "error: $x is not an executable" >&2; exit 2; }; done
[ -f "$preset" ] || { echo "error: preset $preset not found" >&2; exit 2; }
"$b" validate "$preset" > /dev/null
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
. "$root/bench/study/pairs.sh"
run_a() { run_campaign "$a" "$preset" "$work/a.h5" "$threads" "$work/run.log"; }
run_b() { run_campaign "$b" "$preset" "$work/b.h5" "$threads" "$work/run.log"; }
after_pair() { pair_row "$1" "$work/a.h5" "$work/b.h5"; }
ratios=()
pair_header "A core-s" "B core-s" "A / B"
interleaved_pairs "$pairs" run_a run_b after_pair
"$py" - "$root/tests/python" "$work/a.h5" "$work/b.h5" "${ratios[@]}" <<'PY'
import sys, statistics
sys.path.insert(0, sys.argv[1])
from results_digest import differing
fa, fb, s = sys.argv[2], sys.argv[3], [float(x) for x in sys.argv[4:]]
print(f"A / B: median {statistics.median(s):.3f} (range {min(s):.3f}-{max(s):.3f}, {len(s)} pairs)")
bad, n = differing(fa, fb)
print(f"results: {'identical' if not bad else 'different (' + ', '.join(bad) + ')'} in the two builds' last runs "
      f"({n} datasets, timing columns left out)")
PY

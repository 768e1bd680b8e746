#!/usr/bin/env bash
# The exact gravity kernel's block width on a whole flight: one cell of a preset flown with the
# kernel capped at 4 orders per block (PERILUNE_KERNEL_LANES=4) and at the widest the CPU runs
# (8 on AVX-512), one thread each, in interleaved pairs (each pair times both, so a neighbour's
# burst hits one ratio, not one side). Prints each run's flight core-seconds (the sample's
# results/wall_seconds, set-up excluded), the ratio per pair with median and range, and whether
# the two files agree dataset for dataset (tests/python/results_digest.py: they must, the width
# does not change a bit).
#
# Usage: bench/degree/kernel_lanes_ab.sh [--bin PERILUNE] [--pairs N] PRESET [KEY=VALUE ...]
#   KEY=VALUE  overrides the first line "KEY = ..." of the preset (max_days, h_ref_km, i_deg, ...)
# e.g. bench/degree/kernel_lanes_ab.sh --pairs 3 campaigns/presets/song2019-table3-grgm900c.toml max_days=2.0
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
bin="$root/build/bin/perilune"
py=/usr/bin/python3
pairs=3
usage="usage: kernel_lanes_ab.sh [--bin PERILUNE] [--pairs N] PRESET [KEY=VALUE ...]"
while [ $# -gt 0 ]; do
  case "$1" in
    --bin) bin="$2"; shift 2 ;;
    --pairs) pairs="$2"; shift 2 ;;
    *) break ;;
  esac
done
preset="${1:?$usage}"; shift
[ -x "$bin" ] || { echo "error: $bin not found; run scripts/build first" >&2; exit 2; }
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
source "$root/bench/profile/cell_toml.sh"
cell_toml "$preset" "$dir/cell.toml" "$@" || exit 2
fly() {  # fly LANES OUT: LANES "4" caps the kernel, "" leaves it at its widest
  if [ -n "$1" ]; then
    PERILUNE_KERNEL_LANES="$1" "$bin" run "$dir/cell.toml" --out "$2" --overwrite --threads 1 --progress none > "$dir/run.log" 2>&1
  else
    env -u PERILUNE_KERNEL_LANES "$bin" run "$dir/cell.toml" --out "$2" --overwrite --threads 1 --progress none > "$dir/run.log" 2>&1
  fi || { echo "error: the run failed:" >&2; cat "$dir/run.log" >&2; exit 1; }
}
for p in $(seq 1 "$pairs"); do
  fly 4 "$dir/four-$p.h5"
  fly "" "$dir/widest-$p.h5"
done
"$py" - "$dir" "$pairs" "$root/tests/python" <<'PY'
import sys
import h5py
import numpy as np
d, pairs = sys.argv[1], int(sys.argv[2])
sys.path.insert(0, sys.argv[3])
from results_digest import differing
def core_s(f):
    with h5py.File(f, "r") as h:
        return float(np.sum(h["results/wall_seconds"][...]))
ratios = []
for p in range(1, pairs + 1):
    four, wide = core_s(f"{d}/four-{p}.h5"), core_s(f"{d}/widest-{p}.h5")
    ratios.append(four / wide)
    diff = differing(f"{d}/four-{p}.h5", f"{d}/widest-{p}.h5")[0]
    print(f"pair {p}: 4 lanes {four:.2f} core-s, widest {wide:.2f} core-s, ratio {four / wide:.3f}; "
          + ("files equal dataset for dataset" if not diff else "DIFFERENT: " + ", ".join(diff)))
r = sorted(ratios)
print(f"widest / 4 lanes: median {np.median(r):.3f}x (range {r[0]:.3f}-{r[-1]:.3f} over {pairs} pairs)")
PY

#!/usr/bin/env bash
# The exact gravity kernel's block width on a whole flight: one cell of a preset flown with the
# kernel capped at 4 orders per block (PERILUNE_KERNEL_LANES=4, side A) and at the widest the CPU
# runs (8 on AVX-512, side B), one thread, by bench/study/build_ab.sh (interleaved pairs, each
# side's flight core-seconds, A / B with median and range, and whether the two files agree
# dataset for dataset: they must, the width does not change a bit).
#
# Usage: bench/degree/kernel_lanes_ab.sh [--bin PERILUNE] [--pairs N] PRESET [KEY=VALUE ...]
#   KEY=VALUE  overrides the first line "KEY = ..." of the preset (max_days, h_ref_km, i_deg, ...)
# e.g. bench/degree/kernel_lanes_ab.sh --pairs 3 campaigns/presets/song2019-table3-grgm900c.toml max_days=2.0
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
bin="$root/build/bin/perilune"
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
bin=$(cd "$(dirname "$bin")" && pwd)/$(basename "$bin")
dir=$(mktemp -d); trap 'rm -rf "$dir"' EXIT
source "$root/bench/profile/cell_toml.sh"
cell_toml "$preset" "$dir/cell.toml" "$@" || exit 2
# The two sides are the same binary under two environments.
printf '#!/bin/sh\nPERILUNE_KERNEL_LANES=4 exec "%s" "$@"\n' "$bin" > "$dir/four-lanes"
printf '#!/bin/sh\nexec env -u PERILUNE_KERNEL_LANES "%s" "$@"\n' "$bin" > "$dir/widest-lanes"
chmod +x "$dir/four-lanes" "$dir/widest-lanes"
echo "A: 4 orders per block, B: the widest the CPU runs"
bash "$root/bench/study/build_ab.sh" "$dir/four-lanes" "$dir/widest-lanes" "$dir/cell.toml" --pairs "$pairs" --threads 1

#!/usr/bin/env bash
# Which gravity degree an altitude needs: flies bench/degree/degree-{uncontrolled,maintained}.toml
# (circular orbits at 20, 30, 50 and 100 km, six orbits each, LP165P at degree 20, 50, 100 and
# 165, 120 days) and prints the table of docs/models.md (median / largest relative change
# against degree 165). About 11 core-minutes. Usage: bench/degree/degree_table.sh [OUT_DIR] [THREADS]
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../.." && pwd)"
out="${1:-$root/results/degree}"
threads="${2:-0}"
mkdir -p "$out"
bin="$root/build/bin/perilune"
py=/usr/bin/python3
for k in uncontrolled maintained; do
  args=(run "$here/degree-$k.toml" --out "$out/$k.h5" --overwrite --progress none)
  [ "$threads" != 0 ] && args+=(--threads "$threads")
  "$bin" "${args[@]}" | grep -E "^(samples|wall time):"
done
"$py" "$here/degree_table.py" "$out/uncontrolled.h5" "$out/maintained.h5"

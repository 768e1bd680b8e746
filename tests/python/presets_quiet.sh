#!/usr/bin/env bash
# Every preset states its assumptions: `perilune validate` prints no warning for any of them
# (the 2030 epoch beyond the leap-second table is held with [epoch] leap_seconds = "hold"),
# while a campaign that does not state it is warned once.
set -euo pipefail
bin="$1"; root=$(cd "$(dirname "$0")/../.." && pwd)
loud=0
for p in "$root"/campaigns/presets/*.toml; do
  if "$bin" validate "$p" 2>&1 | grep -i "warning"; then echo "  from $(basename "$p")"; loud=1; fi
done
[ $loud -eq 0 ] || { echo "some presets print warnings"; exit 1; }
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
printf '[epoch]\nutc = "2030-01-01T00:00:00"\n[gravity]\ndegree = 8\n' > "$tmp/unstated.toml"
n=$("$bin" validate "$tmp/unstated.toml" 2>&1 | grep -c "leap-second table")
[ "$n" -eq 1 ] || { echo "an unstated 2030 epoch warned $n times, expected once"; exit 1; }
echo "every preset validates without a warning; an unstated epoch beyond the table warns once"

#!/usr/bin/env bash
# The maintained fast presets fly stormer_thrust, so its results must be as reproducible as
# RKF7(8)'s: the maintained quick preset with a 4-sample inclination grid, flown with
# stormer_thrust at 15 s on 1 thread, on 2 threads, and as two shards merged, gives the same
# values bit for bit (every dataset but the timing columns: tests/python/results_digest.py).
set -euo pipefail
bin="$1"; py="$2"; root=$(cd "$(dirname "$0")/../.." && pwd)
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
c="$tmp/st.toml"
sed 's/^method = .*/method = "stormer_thrust"\nstep_s = 15.0/' "$root/campaigns/presets/liu2022-maintained-quick.toml" > "$c"
grep -q '^method = "stormer_thrust"' "$c" || { echo "could not set the method in the copy" >&2; exit 1; }
printf '\n[grid]\n"orbit.i_deg" = [3.0, 27.0, 60.0, 89.0]\n' >> "$c"
run() { "$bin" run "$c" --progress none "$@" > /dev/null; }
run --out "$tmp/t1.h5" --threads 1
run --out "$tmp/t2.h5" --threads 2
run --out "$tmp/s1.h5" --threads 1 --shard 1/2
run --out "$tmp/s2.h5" --threads 1 --shard 2/2
"$bin" merge "$tmp/m.h5" "$tmp/s1.h5" "$tmp/s2.h5" > /dev/null
d() { "$py" "$root/tests/python/results_digest.py" "$1"; }
ref=$(d "$tmp/t1.h5")
[ "$ref" = "$(d "$tmp/t2.h5")" ] || { echo "stormer_thrust: 2 threads differ from 1"; exit 1; }
[ "$ref" = "$(d "$tmp/m.h5")" ] || { echo "stormer_thrust: merged shards differ from the whole run"; exit 1; }
echo "stormer_thrust: 1 thread, 2 threads and 2 merged shards give the same values ($(echo "$ref" | wc -l) digests)"

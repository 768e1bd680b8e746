#!/usr/bin/env bash
# Runs a two-sample campaign with the given perilune binary, then reads the file from Python.
set -euo pipefail
bin="$1"; py="$2"; here=$(cd "$(dirname "$0")" && pwd)
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
cat > "$dir/c.toml" <<'TOML'
[campaign]
name = "python-check"
max_days = 0.5
[orbit]
a_km = 1788.0
e = 0.001
raan_deg = 240.0
[gravity]
degree = 8
[control]
law = "liu2022"
[grid]
"orbit.i_deg" = [3.0, 27.0]
[output]
trajectory_step_min = 30.0
trajectory = ["altitude_km", "a_km", "e", "i_deg", "mass_kg", "thrusting"]
TOML
"$bin" run "$dir/c.toml" --out "$dir/c.h5" --progress none > /dev/null
"$py" "$here/check_results.py" "$dir/c.h5"

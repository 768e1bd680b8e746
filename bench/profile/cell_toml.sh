# Sourced by the cell scripts (bench/profile/cell_profile.sh, bench/study/cell_runs.sh): one cell of
# a map preset as a campaign of one sample - the preset without its [grid], the first line
# "KEY = ..." of each KEY=VALUE overridden (a_km, i_deg, raan_deg, step_s, max_days, ...).
# cell_toml PRESET OUT KEY=VALUE ...: writes OUT, or prints one error naming the key and returns 2.
cell_toml() {
  local preset="$1" out="$2"; shift 2
  [ -f "$preset" ] || { echo "error: preset $preset not found" >&2; return 2; }
  sed -n '/^\[grid\]/q;p' "$preset" > "$out"
  local kv key value
  for kv in "$@"; do
    key="${kv%%=*}"; value="${kv#*=}"
    grep -q "^$key = " "$out" || { echo "error: $preset has no line '$key = ...' to override" >&2; return 2; }
    sed -i "0,/^$key = .*/s//$key = $value/" "$out"
  done
}

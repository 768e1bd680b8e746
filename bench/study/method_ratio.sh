#!/usr/bin/env bash
# A preset as shipped against the same file with [integrator] method = "rkf78" (its reference:
# the method line replaced, the step line dropped), in interleaved pairs so a neighbour's burst
# hits one pair, not one side. The default preset is the acceptance measurement of the fast method: the
# Fig. 14 subset (i = 3 ... 89 deg x Omega = 0, 240 deg, 14 samples, 365 days;
# campaigns/presets/liu2022-fig14-subset-fast.toml). Any other preset whose results have
# maintenance_days works (e.g. liu2022-fig13-subset-fast.toml, or a whole map with --pairs 1).
#
# Usage: bench/study/method_ratio.sh [--bin PERILUNE] [--preset FILE] [--step S] [--pairs N] [--threads N] [--keep DIR]
#   --step S   fly the preset's fixed-step method at step_s = S instead of its own (a step scan:
#              the reference is the same rkf78 copy whatever S is)
# Prints per pair the core-seconds of each side (sum of /results/wall_seconds, rkf78 first) and their ratio,
# then the median and range of the ratios, and for the last pair the agreement the issue asks
# for: median relative difference of maintenance_days and the samples with the same status.
# The surrogate table comes from the cache (PERILUNE_CACHE or the default); a first run builds
# it (about 70 s) before the first pair. Run it alone for figures worth quoting.
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
bin="$root/build/bin/perilune"
py=/usr/bin/python3
pairs=2 threads=$(nproc) keep="" step=""
fast="$root/campaigns/presets/liu2022-fig14-subset-fast.toml"
while [ $# -gt 0 ]; do
  case "$1" in
    --bin) bin="$2"; shift 2 ;;
    --preset) fast="$2"; shift 2 ;;
    --step) step="$2"; shift 2 ;;
    --pairs) pairs="$2"; shift 2 ;;
    --threads) threads="$2"; shift 2 ;;
    --keep) keep="$2"; shift 2 ;;
    *) echo "error: unknown option '$1' (valid: --bin PERILUNE, --preset FILE, --step S, --pairs N, --threads N, --keep DIR)" >&2; exit 2 ;;
  esac
done
[ -x "$bin" ] || { echo "error: $bin not found; run scripts/build first" >&2; exit 2; }
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
out="${keep:-$work}"; mkdir -p "$out"
[ -f "$fast" ] || { echo "error: preset $fast not found" >&2; exit 2; }
grep -q '^method = "rkf78"' "$fast" && { echo "error: $fast already flies rkf78: nothing to compare" >&2; exit 2; }
name=$(basename "$fast")
if [ -n "$step" ]; then
  grep -q '^step_s = ' "$fast" || { echo "error: $fast has no step_s line for --step to set" >&2; exit 2; }
  sed "s/^step_s = .*/step_s = $step/" "$fast" > "$work/stepped.toml"
  fast="$work/stepped.toml"
fi
ref="$work/reference-rkf78.toml"
# The reference: the same file with the method line set to rkf78 and the step line dropped.
sed -e 's/^method = .*/method = "rkf78"/' -e '/^step_s = /d' "$fast" > "$ref"
"$bin" validate "$fast" > /dev/null   # refuses a bad preset before anything runs

. "$root/bench/study/pairs.sh"
run_fast() { run_campaign "$bin" "$fast" "$out/fast.h5" "$threads" "$work/run.log"; }
run_ref() { run_campaign "$bin" "$ref" "$out/rkf78.h5" "$threads" "$work/run.log"; }
after_pair() { pair_row "$1" "$out/rkf78.h5" "$out/fast.h5"; }

ratios=()
echo "$name as shipped${step:+ at step_s = $step} against its rkf78 copy, $threads thread(s)"
pair_header "rkf78 core-s" "fast core-s" ratio
interleaved_pairs "$pairs" run_fast run_ref after_pair
"$py" - "$out/fast.h5" "$out/rkf78.h5" "${ratios[@]}" <<'EOF'
import sys, statistics, h5py, numpy as np
fast, ref, ratios = sys.argv[1], sys.argv[2], [float(x) for x in sys.argv[3:]]
print(f"ratio rkf78 / fast: median {statistics.median(ratios):.3f} (range {min(ratios):.3f}-{max(ratios):.3f}, {len(ratios)} pairs)")
with h5py.File(fast, "r") as a, h5py.File(ref, "r") as b:
    da, db = a["results/maintenance_days"][:], b["results/maintenance_days"][:]
    sa, sb = a["results/status"][:], b["results/status"][:]
    ok = np.isfinite(da) & np.isfinite(db) & (np.abs(db) > 0)
    rel = np.abs(da[ok] - db[ok]) / np.abs(db[ok])
    print(f"maintenance_days: median relative difference {np.median(rel):.4f} over {ok.sum()} samples "
          f"(max {rel.max():.4f})")
    print(f"same status: {int((sa == sb).sum())} of {len(sa)}")
    ea, eb = a["results/n_force_evals"][:], b["results/n_force_evals"][:]
    la, lb = a["results/lifetime_days"][:], b["results/lifetime_days"][:]
    print(f"force evaluations per simulated day: fast {np.median(ea / la):.0f}, rkf78 {np.median(eb / lb):.0f} (medians)")
    # What a step and an evaluation cost, everything included (the step's own work too).
    wa, wb = a["results/wall_seconds"][:], b["results/wall_seconds"][:]
    na, nb = a["results/n_steps"][:], b["results/n_steps"][:]
    print(f"microseconds per step: fast {np.median(wa / na * 1e6):.2f}, rkf78 {np.median(wb / nb * 1e6):.2f}; "
          f"per force evaluation: fast {np.median(wa / ea * 1e6):.2f}, rkf78 {np.median(wb / eb * 1e6):.2f} (medians)")
EOF

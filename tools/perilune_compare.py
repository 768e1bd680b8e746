"""Compares two Perilune results files sample by sample: the same campaign grid flown two
ways (exact kernel vs surrogate, RKF7(8) vs Stormer, two tolerances). Samples are matched by
their grid inputs (/inputs/<axis>), so the files may hold different subsets (an unfinished
run, a coarser check grid); only samples finished in both are compared.

    perilune-compare A.h5 B.h5 [--value lifetime_days ...] [--trajectory mass_kg --until-days 10] [--list]

Prints how many matched samples end with the same status, then per value: samples compared,
median and worst absolute and relative difference, and the worst sample's inputs; --list
prints every matched sample. --trajectory VAR compares a stored trajectory variable over
t <= --until-days (default: all): the median and worst over samples of max |A - B| (mass_kg
over the first days measures the thrust-switch times: a switch moved by dt changes the mass
by the mass rate times dt). A file without a grid is one sample."""
import argparse
import sys

import h5py
import numpy as np


def load(path):
    f = h5py.File(path, "r")
    status = f["results/status"][:]
    raw = f["inputs/grid_index"].attrs.get("axes") if "inputs/grid_index" in f else None
    if raw is None or isinstance(raw, h5py.Empty) or len(raw) == 0:  # no grid: samples by index
        return f, ["sample"], np.arange(len(status), dtype=float)[:, None], status
    axes = [a.decode() if isinstance(a, bytes) else str(a) for a in raw]
    keys = [a.replace(".", "_") for a in axes]
    inputs = np.stack([f["inputs/" + k][:] for k in keys], axis=1)
    return f, keys, inputs, status


def trajectory_drift(fa, fb, pairs, var, until):
    """max |A - B| of trajectory variable var over t <= until, per matched pair."""
    ta, tb = fa["trajectories/time_days"][:], fb["trajectories/time_days"][:]
    n = min(len(ta), len(tb))
    if not np.array_equal(ta[:n], tb[:n]):
        sys.exit("error: the two files sample their trajectories at different times")
    keep = ta[:n] <= until
    out = []
    for i, j in pairs:
        a = fa["trajectories/" + var][i, :n][keep].astype(float)
        b = fb["trajectories/" + var][j, :n][keep].astype(float)
        ok = np.isfinite(a) & np.isfinite(b)
        out.append(np.max(np.abs(a - b)[ok]) if ok.any() else np.nan)
    return np.array(out)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("a")
    p.add_argument("b")
    p.add_argument("--value", action="append", help="results column (default: lifetime_days, maintenance_days, fuel_used_kg)")
    p.add_argument("--trajectory", action="append", default=[], help="trajectory variable to compare (e.g. mass_kg)")
    p.add_argument("--until-days", type=float, default=np.inf, help="compare trajectories over t <= this (days)")
    p.add_argument("--list", action="store_true")
    args = p.parse_args()
    values = args.value or ["lifetime_days", "maintenance_days", "fuel_used_kg"]
    fa, ka, ia, sa = load(args.a)
    fb, kb, ib, sb = load(args.b)
    if ka != kb:
        sys.exit(f"error: grid axes differ: {args.a} has {ka}, {args.b} has {kb}")
    index_b = {tuple(np.round(row, 9)): j for j, row in enumerate(ib)}
    pairs = [(i, index_b[tuple(np.round(row, 9))]) for i, row in enumerate(ia)
             if tuple(np.round(row, 9)) in index_b]
    if pairs:
        same = sum(int(sa[i] == sb[j]) for i, j in pairs)
        print(f"status: the same in {same} of {len(pairs)} matched samples")
    pairs = [(i, j) for i, j in pairs if sa[i] in (1, 2) and sb[j] in (1, 2)]  # impact or max_duration
    if not pairs:
        sys.exit("error: no sample finished in both files")
    print(f"{len(pairs)} samples finished in both ({args.a} vs {args.b}); grid axes {ka}")
    for v in values:
        if v not in fa["results"] or v not in fb["results"]:
            print(f"  {v}: not in both files")
            continue
        x = np.array([fa["results/" + v][i] for i, _ in pairs], dtype=float)
        y = np.array([fb["results/" + v][j] for _, j in pairs], dtype=float)
        ok = np.isfinite(x) & np.isfinite(y)
        d = np.abs(x - y)[ok]
        rel = d / np.maximum(np.abs(x[ok]), 1e-300)
        if d.size == 0:
            print(f"  {v}: no finite pairs")
            continue
        w = int(np.argmax(d))
        worst_inputs = ", ".join(f"{k}={ia[pairs[np.flatnonzero(ok)[w]][0]][n]:g}" for n, k in enumerate(ka))
        print(f"  {v}: median |diff| {np.median(d):.4g} (relative {np.median(rel):.2e}), worst {d[w]:.4g} "
              f"(relative {rel[w]:.2e}) at {worst_inputs}; same within 1%: {np.mean(rel <= 0.01) * 100:.0f}% of samples")
        if args.list:
            for (i, j), xi, yi in zip(pairs, x, y):
                print("    " + ", ".join(f"{k}={ia[i][n]:g}" for n, k in enumerate(ka)) + f": {xi:.6g} vs {yi:.6g}")


    for var in args.trajectory:
        if "trajectories/" + var not in fa or "trajectories/" + var not in fb:
            print(f"  trajectory {var}: not in both files")
            continue
        d = trajectory_drift(fa, fb, pairs, var, args.until_days)
        w = int(np.nanargmax(d))
        span = f"t <= {args.until_days:g} d" if np.isfinite(args.until_days) else "whole flight"
        print(f"  trajectory {var} ({span}): max |diff| per sample, median {np.nanmedian(d):.4g}, worst {d[w]:.4g}"
              + (" at " + ", ".join(f"{k}={ia[pairs[w][0]][n]:g}" for n, k in enumerate(ka)) if ka else ""))


if __name__ == "__main__":
    main()

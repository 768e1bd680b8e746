#!/usr/bin/env python3
"""Per-slice table of a lifetime map's results file: for each value of one grid axis (the
semi-major axis of Figs. 15-18, say), the samples, the impacts with fuel left and where they
happen, the samples at the duration cap, the median lifetime and what the slice cost.

    map_table.py FILE.h5 [--by orbit_a_km] [--where orbit_i_deg] [--every orbit_i_deg=5]

--every AXIS=STEP keeps only the grid points whose AXIS value is a multiple of STEP (the 5 deg
subset of a 1 deg map, to set against a 5 deg run). The cost columns are the sum of the
samples' wall seconds (core-seconds: one sample runs on one thread) and the force evaluations
per sample; the last row is the whole file. Markdown on stdout, for docs/validation.md and
docs/performance.md.
"""
import argparse
import sys

import h5py
import numpy as np


def wilson(k, n, z=1.96):
    """95 % Wilson score interval of k successes in n > 0 trials."""
    p = k / n
    d = 1 + z * z / n
    c = (p + z * z / (2 * n)) / d
    h = z * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / d
    return (c - h, c + h)


def ranges(values, grid):
    """[5, 6, 7, 10, 15] on a 1-step grid -> '5-7, 10, 15': runs of consecutive grid values
    (the grid's own step, so that two values alone, 5 and 25, never read as a range)."""
    v = sorted(set(float(x) for x in values))
    if not v:
        return "-"
    steps = np.diff(sorted(set(float(x) for x in grid)))
    step = float(np.min(steps)) if len(steps) else 0.0
    out, start, prev = [], v[0], v[0]
    for x in v[1:]:
        if step > 0 and abs(x - prev - step) < 1e-9 * max(1.0, abs(x)):
            prev = x
            continue
        out.append(f"{start:g}" if start == prev else f"{start:g}-{prev:g}")
        start = prev = x
    out.append(f"{start:g}" if start == prev else f"{start:g}-{prev:g}")
    return ", ".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("file")
    ap.add_argument("--by", default="orbit_a_km", help="/inputs column whose values split the table")
    ap.add_argument("--where", default="orbit_i_deg", help="/inputs column listed for impacts with fuel left")
    ap.add_argument("--every", action="append", default=[], help="AXIS=STEP: keep AXIS values that are multiples of STEP")
    a = ap.parse_args()
    with h5py.File(a.file, "r") as f:
        for col in (a.by, a.where):
            if col not in f["inputs"]:
                sys.exit(f"error: {a.file}: /inputs/{col} not found (columns: {', '.join(f['inputs'].keys())})")
        res, inp = f["results"], f["inputs"]
        by, where = inp[a.by][...], inp[a.where][...]
        names = {v: k for k, v in (h5py.check_enum_dtype(res["status"].dtype) or {}).items()}
        status = np.array([names.get(int(s), str(s)) for s in res["status"][...]])
        life = res["lifetime_days"][...]
        # The kind's definition (/statistics/impacted_with_fuel_left): an impact after
        # maintenance began and before the fuel ran out.
        fuel_left = (res["maintenance_days"][...] > 0) & np.isnan(res["fuel_depleted_days"][...])
        wall = res["wall_seconds"][...]
        evals = res["n_force_evals"][...] if "n_force_evals" in res else np.full(len(life), np.nan)
        cap = float(np.max(inp["campaign_max_days"][...]))
        keep = np.ones(len(life), dtype=bool)
        for e in a.every:
            axis, step = e.split("=", 1)
            if axis not in inp:
                sys.exit(f"error: --every {e}: /inputs/{axis} not found")
            v = inp[axis][...] / float(step)
            keep &= np.abs(v - np.round(v)) < 1e-9
        done = np.isin(status, ["impact", "max_duration"])
        print(f"{a.file}: {int(keep.sum())} samples kept of {len(life)}; {int((keep & ~done).sum())} not finished "
              f"(failed or pending) left out; cap {cap:g} days\n")
        print(f"| {a.by} | samples | impacts with fuel left (Wilson 95 %) | at those {a.where} | at the cap | "
              "median lifetime [d] | core-s | force evaluations per sample |")
        print("|---|---|---|---|---|---|---|---|")

        def row(label, m):
            m = m & keep & done
            n = int(m.sum())
            if n == 0:
                print(f"| {label} | 0 | - | - | - | - | - | - |")
                return
            left = m & (status == "impact") & fuel_left
            k = int(left.sum())
            lo, hi = wilson(k, n)
            at_cap = int((m & (status == "max_duration")).sum())
            med = float(np.median(life[m]))
            print(f"| {label} | {n} | {k} ({100 * lo:.1f}-{100 * hi:.1f} %) | {ranges(where[left], where[keep])} | {at_cap} | "
                  f"{med:.1f} | {wall[m].sum():.0f} | {np.nanmean(evals[m]):.3g} |")

        for value in sorted(set(by), reverse=True):
            row(f"{value:g}", by == value)
        row("all", np.ones(len(life), dtype=bool))


if __name__ == "__main__":
    main()

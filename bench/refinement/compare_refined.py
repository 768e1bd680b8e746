"""A refined map ([grid] refine) against the uniform grid at its finest spacing.

    compare_refined.py REFINED.h5 UNIFORM.h5 [--axis orbit_i_deg] [--value lifetime_days]

Prints the samples each needed, and for every point of the uniform grid the refined map's value
there (a flown sample, or the nearest flown one along the refined axis - what perilune-plot
draws), the points where the two disagree (class: impact / max_duration / impacted with fuel
left, or relative difference above the refinement threshold), and the long-life bands
(max_duration runs) of each, with their edges. Only points of the uniform grid are compared;
other grid axes must match (one RAAN, say).
"""
import argparse
import sys

import h5py
import numpy as np


def load(path, axis, value):
    with h5py.File(path, "r") as f:
        st = f["results/status"][...]
        x = np.round(f["inputs/" + axis][...], 9)
        v = f["results/" + value][...]
        m = f["results/maintenance_days"][...] if "maintenance_days" in f["results"] else np.zeros_like(v)
        fd = f["results/fuel_depleted_days"][...] if "fuel_depleted_days" in f["results"] else np.full_like(v, 1.0)
        thr = float(f.attrs.get("refine_threshold", 0.1))
    flown = np.isin(st, (1, 2))
    cls = np.where(st == 2, "max_duration", np.where((st == 1) & (m > 0) & np.isnan(fd), "fuel_left", "impact"))
    order = np.argsort(x[flown])
    return x[flown][order], v[flown][order], cls[flown][order], int(flown.sum()), int(len(st)), thr


def bands(x, cls):
    out, start = [], None
    for k in range(len(x)):
        if cls[k] == "max_duration" and start is None:
            start = x[k]
        if cls[k] != "max_duration" and start is not None:
            out.append((start, x[k - 1]))
            start = None
    if start is not None:
        out.append((start, x[-1]))
    return out


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("refined")
    ap.add_argument("uniform")
    ap.add_argument("--axis", default="orbit_i_deg")
    ap.add_argument("--value", default="lifetime_days")
    a = ap.parse_args()
    rx, rv, rc, r_flown, r_total, thr = load(a.refined, a.axis, a.value)
    ux, uv, uc, u_flown, _, _ = load(a.uniform, a.axis, a.value)
    print(f"samples flown: refined {r_flown} (of {r_total} candidates and base points), uniform {u_flown}: "
          f"{r_flown / u_flown:.2f} of the uniform grid's")
    # the refined map on the uniform points: the nearest flown sample along the axis
    near = np.abs(ux[:, None] - rx[None, :]).argmin(axis=1)
    exact = np.isclose(rx[near], ux)
    fv, fc = rv[near], rc[near]
    rel = np.abs(fv - uv) / np.maximum(np.maximum(np.abs(fv), np.abs(uv)), 1e-300)
    differ = (fc != uc) | (rel > thr)
    print(f"uniform points: {len(ux)}; flown by the refined run too: {int(exact.sum())} "
          f"(value equal there: {int((exact & (rel == 0)).sum())}); filled by the nearest flown sample: {int((~exact).sum())}")
    print(f"points where the refined map disagrees with the uniform one (class, or relative difference > {thr:g}): "
          f"{int(differ.sum())}")
    for k in np.nonzero(differ)[0]:
        print(f"  {a.axis} = {ux[k]:g}: uniform {uv[k]:.2f} ({uc[k]}), refined {fv[k]:.2f} ({fc[k]}) from {rx[near[k]]:g}")
    print("long-life bands (max_duration), uniform: " + ", ".join(f"{lo:g}-{hi:g}" for lo, hi in bands(ux, uc)))
    print("long-life bands (max_duration), refined: " + ", ".join(f"{lo:g}-{hi:g}" for lo, hi in bands(rx, rc)))


if __name__ == "__main__":
    sys.exit(main())

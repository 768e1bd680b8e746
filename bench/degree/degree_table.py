#!/usr/bin/env python3
"""The gravity-degree table of docs/models.md from the two campaigns of bench/degree: for each
altitude and degree, the median and largest relative change of each orbit's lifetime
(uncontrolled), maintained time and fuel used (maintained, 20 mN) against its degree-165 value
over the six orbits (three inclinations x two nodes), and the lowest degree from which
every higher one keeps the largest change within 5 %. Usage: degree_table.py UNCONTROLLED.h5 MAINTAINED.h5"""
import sys

import h5py
import numpy as np

DEGREES = (20, 50, 100)
TOLERANCE = 0.05


def table(path, column):
    with h5py.File(path, "r") as f:
        v = f["results/" + column][...]
        alt = f["inputs/orbit_altitude_km"][...]
        deg = f["inputs/gravity_degree"][...]
        status = f["results/status"][...]
    out = {}
    for h in sorted(set(alt)):
        ref_rows = (alt == h) & (deg == 165)
        ref = v[ref_rows]
        for d in DEGREES:
            rows = (alt == h) & (deg == d)
            assert (status[rows] != 3).all() and (status[ref_rows] != 3).all(), "a failed sample in the table"
            rel = np.abs(v[rows] - ref) / np.abs(ref)
            out[(h, d)] = (float(np.median(rel)), float(np.max(rel)))
    return out


def converged(t, h):
    """The lowest degree from which every higher one stays within the tolerance."""
    best = 165
    for d in reversed(DEGREES):
        if t[(h, d)][1] > TOLERANCE:
            break
        best = d
    return best


def main():
    unc, mnt = sys.argv[1], sys.argv[2]
    columns = [("lifetime, uncontrolled", table(unc, "lifetime_days")),
               ("maintained time, 20 mN", table(mnt, "maintenance_days")),
               ("fuel used, 20 mN", table(mnt, "fuel_used_kg"))]
    heights = sorted({h for h, _ in columns[0][1]})
    print("| altitude | quantity | " + " | ".join(f"degree {d}" for d in DEGREES) + " | converged (max <= 5 %) |")
    print("|---|---|" + "---|" * len(DEGREES) + "---|")
    for h in heights:
        for name, t in columns:
            cells = " | ".join(f"{100 * t[(h, d)][0]:.1f} % / {100 * t[(h, d)][1]:.1f} %" for d in DEGREES)
            print(f"| {h:g} km | {name} | {cells} | {converged(t, h)} |")


main()

"""Tuned against default weights, from results files (docs/validation.md, "Tuned Fig. 11 scan").

    tuning_report.py scan TUNED.h5 DEFAULT.h5
        per-inclination table of the maintained days with tuned and default weights and the
        tuner's 30-day objective J (default -> tuned), and the tuning-quality statistics: how
        often a better objective gave a longer maintained orbit, the rank correlation between
        the objective's gain and the maintained-time gain, the tuning cost.
    tuning_report.py maxima FILE.h5 [FILE.h5 ...]
        the local maximum of the maintained days around each frozen inclination (1, 27, 48, 58,
        90 deg) per RAAN, over the points of every file pooled (the local-maxima campaigns, the
        one-RAAN tuned Fig. 11 scan at its RAAN): the best inclination of each window, flagged
        when a neighbour one step away is higher or was not flown (the maximum may lie outside).

Markdown to stdout. Reads only the results-file contract (/inputs, /results, /tuning).
"""
import sys
import tomllib

import h5py
import numpy as np

WINDOWS = [(0, 2, 1), (25, 29, 27), (46, 50, 48), (56, 60, 58), (88, 90, 90)]


def load(path):
    with h5py.File(path, "r") as f:
        d = {"name": f.attrs.get("campaign_name", path)}
        d["i"] = f["inputs/orbit_i_deg"][...]
        d["raan"] = f["inputs/orbit_raan_deg"][...] if "orbit_raan_deg" in f["inputs"] else np.full(d["i"].size, np.nan)
        for k in ("maintenance_days", "lifetime_days", "status", "burn_count", "out_of_band_fraction"):
            d[k] = f["results/" + k][...]
        if "tuning" in f:
            t = f["tuning"]
            d["tuned_sample"] = t["sample"][...].astype(int)
            d["J0"] = t["default_objective"][...]
            d["J1"] = t["best_objective"][...]
            d["tune_core_s"] = t["core_seconds"][...]
            d["horizon"] = t["horizon_days"][...] if "horizon_days" in t else np.full(d["J0"].size, 30.0)
    if isinstance(d["name"], bytes):
        d["name"] = d["name"].decode()
    return d


def ranks(x):
    r = np.empty(x.size)
    r[np.argsort(x, kind="stable")] = np.arange(x.size)
    return r


def spearman(x, y):
    return float(np.corrcoef(ranks(x), ranks(y))[0, 1])


def scan(tuned_path, default_path):
    t, d = load(tuned_path), load(default_path)
    by_i = {float(i): k for k, i in enumerate(d["i"])}
    rows = []
    for o, s in enumerate(t["tuned_sample"]):
        i = float(t["i"][s])
        if i not in by_i:
            continue
        k = by_i[i]
        rows.append((i, d["maintenance_days"][k], t["maintenance_days"][s], t["J0"][o], t["J1"][o], t["tune_core_s"][o]))
    rows.sort()
    a = np.array(rows)
    inc, m0, m1, J0, J1, cost = a.T
    print(f"Tuned `{t['name']}` against default `{d['name']}`: {len(rows)} inclinations\n")
    print("| i [deg] | maintained, default [d] | maintained, tuned [d] | change | J default -> tuned |")
    print("|---|---|---|---|---|")
    for r in rows:
        print(f"| {r[0]:g} | {r[1]:.2f} | {r[2]:.2f} | {100 * (r[2] / r[1] - 1):+.1f} % | {r[3]:.3g} -> {r[4]:.3g} |")
    better_J = J1 < J0
    longer = m1 > m0 + 1e-9
    shorter = m1 < m0 - 1e-9
    print()
    print(f"- Objective improved at {better_J.sum()} of {len(rows)} inclinations; of those, the maintained time grew at "
          f"{(better_J & longer).sum()}, fell at {(better_J & shorter).sum()}, stayed at {(better_J & ~longer & ~shorter).sum()}.")
    gain_J = np.where(better_J, 1.0 - J1 / J0, 0.0)
    gain_m = m1 / m0 - 1.0
    print(f"- Maintained time with tuned weights: median change {100 * np.median(gain_m):+.1f} %, "
          f"range {100 * gain_m.min():+.1f} % (i = {inc[np.argmin(gain_m)]:g}) to {100 * gain_m.max():+.1f} % (i = {inc[np.argmax(gain_m)]:g}); "
          f"mean of the scan {m0.mean():.1f} -> {m1.mean():.1f} days.")
    print(f"- Rank correlation (Spearman) between the objective's relative gain and the maintained-time change: "
          f"{spearman(gain_J, gain_m):+.2f}; between the tuned objective and the tuned maintained time across "
          f"inclinations: {spearman(J1, m1):+.2f}.")
    fell = np.argsort(gain_m)[:5]
    print("- Largest losses: " + ", ".join(f"i = {inc[k]:g} ({100 * gain_m[k]:+.1f} %, J {J0[k]:.3g} -> {J1[k]:.3g})" for k in fell))
    print(f"- Tuning cost: {cost.sum():.0f} core-s in all, {np.median(cost):.0f} core-s per orbit (median), "
          f"horizon {np.unique(t['horizon'])} days.")
    for lo, hi, centre in WINDOWS:
        sel = (inc >= lo) & (inc <= hi)
        if sel.any():
            kd, kt = np.argmax(np.where(sel, m0, -1)), np.argmax(np.where(sel, m1, -1))
            print(f"- Window {lo}-{hi} deg (frozen ~{centre}): default best i = {inc[kd]:g} ({m0[kd]:.1f} d), tuned best i = {inc[kt]:g} ({m1[kt]:.1f} d)")


def window_maxima(d, raan_value):
    """Per window: (i, maintained days, local) of the best inclination flown in the window.
    local: both neighbours one inclination step away (flown, at this RAAN) are lower; at an end
    of the range (0 or 90 deg) the one neighbour."""
    sel_r = np.isclose(d["raan"], raan_value) if not np.isnan(raan_value) else np.ones(d["i"].size, bool)
    i_all = d["i"][sel_r]
    m_all = d["maintenance_days"][sel_r]
    order = np.argsort(i_all)
    i_all, m_all = i_all[order], m_all[order]
    out = []
    for lo, hi, centre in WINDOWS:
        sel = (i_all >= lo) & (i_all <= hi)
        if not sel.any():
            out.append(None)
            continue
        idx = np.flatnonzero(sel)
        k = int(idx[np.argmax(m_all[idx])])
        # Neighbours only at the file's inclination step (a gap to the next window is no neighbour).
        step = np.min(np.diff(np.unique(i_all))) if np.unique(i_all).size > 1 else 0.0
        below = m_all[k - 1] if k > 0 and i_all[k] - i_all[k - 1] <= step + 1e-9 else None
        above = m_all[k + 1] if k + 1 < i_all.size and i_all[k + 1] - i_all[k] <= step + 1e-9 else None
        local = ((below is not None and below < m_all[k]) or i_all[k] == 0.0) and \
                ((above is not None and above < m_all[k]) or i_all[k] == 90.0)
        out.append((i_all[k], m_all[k], local))
    return out


def maxima(paths):
    """Pools every file's flown points per RAAN (a file without an orbit.raan_deg axis, such as
    the one-RAAN Fig. 11 scan, contributes at its campaign's orbit.raan_deg)."""
    pool = {"i": [], "raan": [], "maintenance_days": []}
    cost, orbits = 0.0, 0
    for path in paths:
        d = load(path)
        raan = d["raan"]
        if np.all(np.isnan(raan)):
            with h5py.File(path, "r") as f:
                text = f.attrs["campaign_toml"]
            text = text.decode() if isinstance(text, bytes) else text
            raan = np.full(d["i"].size, float(tomllib.loads(text)["orbit"]["raan_deg"]))
        pool["i"].append(d["i"])
        pool["raan"].append(raan)
        pool["maintenance_days"].append(d["maintenance_days"])
        if "tune_core_s" in d:
            cost += d["tune_core_s"].sum()
            orbits += d["tune_core_s"].size
    d = {k: np.concatenate(v) for k, v in pool.items()}
    tables = [(r, window_maxima(d, r)) for r in np.unique(d["raan"])]
    print("| Omega [deg] | " + " | ".join(f"near {c} deg: i, maintained" for _, _, c in WINDOWS) + " |")
    print("|---|" + "---|" * len(WINDOWS))
    for r, mx in tables:
        cells = []
        for m in mx:
            cells.append("-" if m is None else f"{m[0]:g} deg, **{m[1]:.1f} d**" + ("" if m[2] else " (not a local maximum of the flown points)"))
        print(f"| {r:g} | " + " | ".join(cells) + " |")
    print(f"\nTuning cost of the files: {cost:.0f} core-s for {orbits} orbits.")


if __name__ == "__main__":
    if len(sys.argv) >= 4 and sys.argv[1] == "scan":
        scan(sys.argv[2], sys.argv[3])
    elif len(sys.argv) >= 3 and sys.argv[1] == "maxima":
        maxima(sys.argv[2:])
    else:
        print(__doc__)
        sys.exit(2)

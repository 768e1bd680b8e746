"""Plots from Perilune results files.

    perilune-plot elements FILE.h5 [--sample K] --out PNG     element histories, arcs coloured
                                                              by engine state (thrusting /
                                                              commanded but in shadow / coasting)
    perilune-plot histogram FILE.h5 [--sample K] --out PNG    altitude histogram during maintenance
    perilune-plot lifetime-map FILE.h5 [--value lifetime_days] --out PNG
                                                              map over two grid axes, logarithmic
                                                              colour, 365-day cap, hatching where
                                                              the sample impacted with fuel left
"""
import argparse
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.colors import LogNorm  # noqa: E402

STATE_COLOURS = {0: ("coasting", "#7f7f7f"), 1: ("thrusting", "#d62728"), 2: ("on, in shadow", "#1f77b4")}


def title_of(f, extra=""):
    name = f.attrs["campaign_name"]
    name = name.decode() if isinstance(name, bytes) else name
    return f"{name}{extra}"


def plot_elements(args):
    with h5py.File(args.file, "r", swmr=True) as f:
        t = f["trajectories/time_days"][...]
        tr = f["trajectories"]
        want = [("altitude_km", "altitude [km]"), ("a_km", "a [km]"), ("e", "e [-]"), ("i_deg", "i [deg]")]
        want = [w for w in want if w[0] in tr]
        if not want:
            sys.exit("error: the file has no element trajectories")
        state = tr["thrusting"][args.sample] if "thrusting" in tr else np.zeros_like(t)
        fig, axes = plt.subplots(len(want), 1, figsize=(10, 2.4 * len(want)), sharex=True)
        axes = np.atleast_1d(axes)
        for ax, (var, label) in zip(axes, want):
            y = tr[var][args.sample]
            for code, (name, colour) in STATE_COLOURS.items():
                yy = np.where(state == code, y, np.nan)
                ax.plot(t, yy, ".", ms=1.5, color=colour, label=name)
            ax.set_ylabel(label)
            ax.grid(alpha=0.3)
        axes[0].legend(loc="upper right", markerscale=6, fontsize=8)
        axes[-1].set_xlabel("time since epoch [days]")
        fig.suptitle(title_of(f, f", sample {args.sample}: osculating elements (lunar equator of epoch)"))
        fig.tight_layout()
        fig.savefig(args.out, dpi=110)


def plot_histogram(args):
    with h5py.File(args.file, "r", swmr=True) as f:
        d = f["results/altitude_fraction"]
        edges = d.attrs["bin_edges_km"]
        frac = d[args.sample]
        labels = []
        for lo, hi in zip(edges[:-1], edges[1:]):
            labels.append(f"<{hi:g}" if np.isinf(lo) else (f">={lo:g}" if np.isinf(hi) else f"{lo:g}-{hi:g}"))
        fig, ax = plt.subplots(figsize=(9, 4))
        ax.bar(range(len(frac)), 100 * frac, color="#2ca02c")
        ax.set_xticks(range(len(frac)), labels, rotation=45)
        ax.set_xlabel("altitude [km]")
        ax.set_ylabel("time during maintenance [%]")
        ax.set_title(title_of(f, f", sample {args.sample}: altitude during maintenance"))
        ax.grid(axis="y", alpha=0.3)
        fig.tight_layout()
        fig.savefig(args.out, dpi=110)


def plot_map(args):
    with h5py.File(args.file, "r", swmr=True) as f:
        st = f["statistics"]
        if args.value not in st:
            sys.exit(f"error: /statistics/{args.value} not found (is this a grid campaign?)")
        v = st[args.value]
        axes = [h5py.h5ds.get_scale_name(d[0].id).decode() if hasattr(d[0], "id") else d.label for d in v.dims]
        scales = [v.dims[k][0][...] for k in range(v.ndim)]
        if v.ndim != 2:
            sys.exit("error: lifetime-map needs a campaign with exactly two grid axes")
        z = np.minimum(v[...], 365.0)
        fuel_left = st["impacted_with_fuel_left"][...] if "impacted_with_fuel_left" in st else np.zeros_like(z)
        fig, ax = plt.subplots(figsize=(10, 5))
        x, y = scales[1], scales[0]
        mesh = ax.pcolormesh(x, y, np.maximum(z, 0.1), norm=LogNorm(vmin=max(0.1, np.nanmin(z)), vmax=365.0),
                             shading="nearest", cmap="viridis")
        hatch = np.where(fuel_left > 0.5, 1.0, np.nan)
        if np.isfinite(hatch).any():
            ax.pcolor(x, y, hatch, hatch="///", alpha=0.0, shading="nearest")
        cb = fig.colorbar(mesh, ax=ax)
        cb.set_label(f"{args.value} [days, capped at 365]")
        ax.set_xlabel(axes[1])
        ax.set_ylabel(axes[0])
        ax.set_title(title_of(f, f": {args.value} (hatched: impacted with fuel left)"))
        fig.tight_layout()
        fig.savefig(args.out, dpi=110)


def main():
    p = argparse.ArgumentParser(prog="perilune-plot", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = p.add_subparsers(dest="kind", required=True)
    for name in ("elements", "histogram", "lifetime-map"):
        s = sub.add_parser(name)
        s.add_argument("file")
        s.add_argument("--out", required=True)
        s.add_argument("--sample", type=int, default=0)
        s.add_argument("--value", default="lifetime_days")
    args = p.parse_args()
    {"elements": plot_elements, "histogram": plot_histogram, "lifetime-map": plot_map}[args.kind](args)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()

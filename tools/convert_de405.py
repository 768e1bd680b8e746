"""Convert Debian's casacore-data-jpl-de405 table to Perilune's HDF5 Chebyshev file.

The casacore table (/usr/share/casacore/data/ephemerides/DE405) holds one row per 32-day
record: column MJD (TDB start) and x (1018 doubles, the standard DE405 record without its
two leading date words, so a 1-based JPL pointer p is at 0-based index p - 3). This script
slices the bodies Perilune uses into [record, sub-interval, component, coefficient] arrays.
Layout of the output: docs/models.md and io/chebyshev_file.hpp.
"""
import argparse
import os
import sys
import time

import h5py
import numpy as np
from casacore.tables import table

TABLE = "/usr/share/casacore/data/ephemerides/DE405"
# name: (1-based JPL pointer, coefficients per component, sub-intervals)
BODIES = {
    "moon": (441, 13, 8),        # geocentric Moon, km
    "emb": (231, 13, 2),         # Earth-Moon barycentre, km
    "sun": (753, 11, 2),         # Sun, km
    "librations": (899, 10, 4),  # Euler angles phi, theta, psi, rad
}


class Progress:
    """perilune's progress style on stderr: a bar on a terminal, a line per step otherwise."""

    def __init__(self, mode, label, total, unit):
        self.mode = ("bar" if sys.stderr.isatty() else "log") if mode == "auto" else mode
        self.label, self.total, self.unit, self.t0, self.done = label, total, unit, time.monotonic(), 0

    def step(self, what):
        self.done += 1
        if self.mode == "none":
            return
        elapsed = time.monotonic() - self.t0
        eta = elapsed / self.done * (self.total - self.done)
        line = f"{self.label}: {self.done}/{self.total} {self.unit}, elapsed {elapsed:.0f}s"
        line += f", ETA {eta:.0f}s, {what}" if self.done < self.total else f", {what}"
        if self.mode == "bar":
            sys.stderr.write("\r" + line + "   " + ("\n" if self.done == self.total else ""))
        else:
            sys.stderr.write(line + "\n")
        sys.stderr.flush()


def main():
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("out", nargs="?", default=os.path.join(root, "data", "de405.h5"))
    ap.add_argument("--progress", choices=("auto", "bar", "log", "none"), default="auto")
    args = ap.parse_args()
    out = args.out
    progress = Progress(args.progress, "DE405 conversion", 2 + len(BODIES), "steps")
    if not os.path.isdir(TABLE):
        sys.exit(f"error: {TABLE} not found; install Debian's casacore-data-jpl-de405")
    t = table(TABLE, ack=False)
    kw = t.getkeywords()
    mjd = np.asarray(t.getcol("MJD"), dtype=float)
    progress.step(f"read {len(mjd)} record dates")
    x = np.asarray(t.getcol("x"), dtype=float)
    t.close()
    progress.step(f"read {x.size * 8 / 1e6:.0f} MB of coefficients")
    step = float(kw["dMJD"])
    if not np.allclose(np.diff(mjd), step):
        sys.exit("error: DE405 records are not contiguous")
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    tmp = out + ".tmp"
    with h5py.File(tmp, "w") as f:
        f.attrs["format"] = "perilune-de405"
        f.attrs["jd_start"] = mjd[0] + 2400000.5
        f.attrs["record_days"] = step
        f.attrs["n_records"] = float(len(mjd))
        f.attrs["emrat"] = float(kw["EMRAT"])
        f.attrs["au_km"] = float(kw["AU"])
        f.attrs["source"] = TABLE
        for name, (ptr, ncoef, nsub) in BODIES.items():
            start = ptr - 3
            block = x[:, start:start + 3 * ncoef * nsub]
            arr = block.reshape(len(mjd), nsub, 3, ncoef)
            d = f.create_dataset(name, data=arr)
            d.attrs["n_sub"] = float(nsub)
            d.attrs["n_coef"] = float(ncoef)
            d.attrs["units"] = "rad" if name == "librations" else "km"
            progress.step(f"wrote {name}")
    os.replace(tmp, out)
    print(f"wrote {out}: {len(mjd)} records, JD {mjd[0] + 2400000.5} to {mjd[-1] + step + 2400000.5}")


if __name__ == "__main__":
    main()

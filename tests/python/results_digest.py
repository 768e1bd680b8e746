#!/usr/bin/env python3
"""Digest of a results file's values: one SHA-256 per dataset of /inputs, /results,
/trajectories, /statistics and the fixed groups (e.g. /tuning), over the raw bytes of the
stored values. Timing columns (results/wall_seconds, tuning/core_seconds) and datasets that
did not exist in format 1 (results/stop_event) are left out, so the digests of two runs of
the same campaign compare the physics, bit for bit, across format versions.

With attributes=True (--attributes) every root attribute is digested too, but for those that
name the machine or the moment (created_utc, software_version, gravity_file: the data path):
what tests/python/presets_bit_identical.py holds the presets' files to. The gravity_surrogate
text is digested without its provenance (built in N s or read, and the cache file's path): a
build's wall time depends on the machine's load, and the same surrogate read from a cache is the
same physics.

Usage: results_digest.py FILE.h5 [--attributes] [--json OUT]"""
import hashlib
import json
import re
import sys

import h5py
import numpy as np

SKIP = {"results/wall_seconds", "tuning/core_seconds", "results/stop_event"}
MACHINE_ATTRIBUTES = {"created_utc", "software_version", "gravity_file"}
SURROGATE_PROVENANCE = re.compile(r"(built in \d+ s|read) \([^)]*\), ")


def digest(path, attributes=False):
    out = {}
    with h5py.File(path, "r") as f:
        def visit(name, obj):
            if not isinstance(obj, h5py.Dataset) or name in SKIP:
                return
            top = name.split("/")[0]
            if top in ("sample", "altitude_bin", "weight_component", "fuel_fraction_pct"):
                return
            data = obj[...]
            if data.dtype.kind == "O":  # variable-length strings: their text, not the pointers
                text = [x.decode() if isinstance(x, bytes) else str(x) for x in np.ravel(data)]
                out[name] = hashlib.sha256("\0".join(text).encode()).hexdigest()
                return
            if data.dtype.kind == "f":
                data = np.ascontiguousarray(data.astype(data.dtype.newbyteorder("<")))
            out[name] = hashlib.sha256(np.ascontiguousarray(data).tobytes()).hexdigest()
        f.visititems(visit)
        names = [k for k in f.attrs if k not in MACHINE_ATTRIBUTES] if attributes else \
            ("gravity_surrogate", "control_law", "gravity_model", "n_samples")
        for k in names:
            if k in f.attrs:
                v = f.attrs[k]
                if k == "gravity_surrogate":
                    v = SURROGATE_PROVENANCE.sub("", v.decode() if isinstance(v, bytes) else str(v))
                out["@" + k] = hashlib.sha256(str(v).encode()).hexdigest()
    return out


def differing(path_a, path_b):
    """The datasets (and digested attributes) whose digests differ between two files, sorted;
    empty when the two agree bit for bit. Also the size of the first file's digest."""
    a, b = digest(path_a), digest(path_b)
    return sorted(k for k in set(a) | set(b) if a.get(k) != b.get(k)), len(a)


if __name__ == "__main__":
    args = sys.argv[1:]
    with_attributes = "--attributes" in args
    args = [a for a in args if a != "--attributes"]
    d = digest(args[0], with_attributes)
    if len(args) > 2 and args[1] == "--json":
        with open(args[2], "w") as fh:
            json.dump(d, fh, indent=1, sort_keys=True)
    else:
        print(json.dumps(d, indent=1, sort_keys=True))

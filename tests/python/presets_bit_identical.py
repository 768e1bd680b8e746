#!/usr/bin/env python3
"""Every quick preset, and one full-fidelity single orbit (the study's uncontrolled i = 3 deg
case, LP165P 165x165, 1e-10), gives the same values bit for bit as the main that preceded
the mission-kind refactoring: tests/golden/<preset>.json holds the digests of that
version's results files (tests/python/results_digest.py). A deliberate change of the
physics regenerates them:
    for p in ...; do perilune run campaigns/presets/$p.toml --out /tmp/$p.h5 --overwrite
                     tests/python/results_digest.py /tmp/$p.h5 --json tests/golden/$p.json; done
Usage: presets_bit_identical.py PERILUNE_BINARY"""
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(__file__))
from results_digest import digest  # noqa: E402

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
golden = os.path.join(root, "tests", "golden")
binary = sys.argv[1]
failures = []
with tempfile.TemporaryDirectory() as tmp:
    for name in sorted(os.listdir(golden)):
        preset = name[:-len(".json")]
        out = os.path.join(tmp, preset + ".h5")
        subprocess.run([binary, "run", os.path.join(root, "campaigns", "presets", preset + ".toml"), "--out", out,
                        "--progress", "none"], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        with open(os.path.join(golden, name)) as fh:
            want = json.load(fh)
        got = digest(out)
        # Every dataset the previous main wrote must be identical; datasets added since (a new
        # input key, say) are listed, not compared.
        diff = sorted(k for k in want if want.get(k) != got.get(k))
        added = sorted(set(got) - set(want))
        print(f"{preset}: {len(want)} datasets, {'identical' if not diff else 'DIFFERENT: ' + ', '.join(diff)}"
              + (f" (new: {', '.join(added)})" if added else ""))
        if diff:
            failures.append(preset)
if failures:
    sys.exit("not bit-identical: " + ", ".join(failures))

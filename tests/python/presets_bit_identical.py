#!/usr/bin/env python3
"""Every quick preset (the maintained quick preset among them), the quick-start and one
full-fidelity single orbit (the study's uncontrolled i = 3 deg case, LP165P 165x165, 1e-10)
give the same values and root attributes bit for bit as the golden digests in
tests/golden/<preset>.json (tests/python/results_digest.py --attributes: every dataset but the
timing columns, every root attribute but those naming the machine or the moment). The
digests were first taken before the mission-kind refactoring and extended to every quick
preset and to the attributes before the architecture refactoring, so a refactoring is
held to bit-identical files. A deliberate change of the physics regenerates them:
    for p in ...; do perilune run campaigns/presets/$p.toml --out /tmp/$p.h5 --overwrite
                     tests/python/results_digest.py /tmp/$p.h5 --attributes --json tests/golden/$p.json; done
A quick preset without a golden digest fails the test (a new preset adds its digest). Every
impact row of these files has min_altitude_km >= -0.001 km: no flight continues below the
surface.
Run: ctest -R presets_bit_identical (pytest, PERILUNE_BINARY set)"""
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(__file__))
from results_digest import digest  # noqa: E402
from checks import perilune_binary  # noqa: E402

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
golden = os.path.join(root, "tests", "golden")
binary = perilune_binary()


def test_presets_bit_identical():
    failures = []
    with tempfile.TemporaryDirectory() as tmp:
        for name in sorted(os.listdir(golden)):
            preset = name[:-len(".json")]
            out = os.path.join(tmp, preset + ".h5")
            subprocess.run([binary, "run", os.path.join(root, "campaigns", "presets", preset + ".toml"), "--out", out,
                            "--progress", "none"], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            with open(os.path.join(golden, name)) as fh:
                want = json.load(fh)
            got = digest(out, attributes=True)
            # Every dataset the previous main wrote must be identical; datasets added since (a new
            # input key, say) are listed, not compared.
            diff = sorted(k for k in want if want.get(k) != got.get(k))
            added = sorted(set(got) - set(want))
            print(f"{preset}: {len(want)} datasets, {'identical' if not diff else 'DIFFERENT: ' + ', '.join(diff)}"
                  + (f" (new: {', '.join(added)})" if added else ""))
            if diff:
                failures.append(preset)
            # No flight continues below the surface: an impact row ends at the first crossing.
            import h5py  # noqa: E402
            with h5py.File(out, "r") as f:
                if "min_altitude_km" in f["results"]:
                    impact = f["results/status"][...] == 1
                    low = f["results/min_altitude_km"][...][impact]
                    if low.size and low.min() < -0.001:
                        failures.append(f"{preset}: an impact row has min_altitude_km {low.min():.4f} km, below -0.001 km")
    missing = sorted(p[:-len(".toml")] for p in os.listdir(os.path.join(root, "campaigns", "presets"))
                     if p.endswith("-quick.toml") and not os.path.exists(os.path.join(golden, p[:-len(".toml")] + ".json")))
    if missing:
        failures.append("no golden digest for " + ", ".join(missing))
    assert not failures, "not bit-identical: " + ", ".join(failures)

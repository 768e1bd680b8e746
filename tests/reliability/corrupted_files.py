#!/usr/bin/env python3
"""Damaged results files never hang, crash or pass for good ones: N seeded copies of a finished
quick-preset file (Figs. 13-14 map, ~110 kB), each with 1-8 random bits flipped, given to
`perilune summary`. Every outcome must be one of
  - refused: exit status 2 and one "error:" line naming the file;
  - identical: exit status 0 and the same output as the undamaged file (the flip hit unused bytes);
never exit status 1, more than 30 s, or exit 0 with a different output (a silently different
file); and SIGTERM ends a command that does not watch the stop flag within a second (130). A crash (a signal) is counted apart: HDF5 1.10 still crashes on a flipped bit in the
global heap that holds variable-length string attributes (no checksum there); --allow-crashes F
tolerates that fraction of them (the test suite: 0.02), stated in the tally. The tally is printed.
Run: ctest -R corrupted_files (pytest: PERILUNE_BINARY set, 120 copies, 2 % crashes tolerated), or by hand:
  corrupted_files.py PERILUNE_BINARY [N] [--allow-crashes F]"""
import os
import random
import subprocess
import sys
import tempfile
import time

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
preset = os.path.join(root, "campaigns", "presets", "liu2022-fig13-14-lifetime-maps-quick.toml")


def damaged_copies(binary, n, allow):
    """Flies the preset, checks n damaged copies and SIGTERM; prints the tally, returns what went wrong."""
    tally = {"refused": 0, "identical": 0, "silently different": 0, "hang": 0, "status 1": 0, "crash": 0}
    crashes = []
    bad = []
    with tempfile.TemporaryDirectory() as tmp:
        base = os.path.join(tmp, "base.h5")
        subprocess.run([binary, "run", preset, "--out", base, "--progress", "none"], check=True, capture_output=True)
        want = subprocess.run([binary, "summary", base], capture_output=True, text=True).stdout.replace(base, "FILE")
        data = open(base, "rb").read()
        t0 = time.time()
        for k in range(n):
            rng = random.Random(k)
            d = bytearray(data)
            for _ in range(rng.randint(1, 8)):
                i = rng.randrange(len(d))
                d[i] ^= 1 << rng.randrange(8)
            path = os.path.join(tmp, f"c{k}.h5")
            open(path, "wb").write(d)
            try:
                r = subprocess.run([binary, "summary", path], capture_output=True, text=True, timeout=30)
            except subprocess.TimeoutExpired:
                tally["hang"] += 1
                bad.append(f"c{k}: more than 30 s")
                continue
            errors = [line for line in r.stderr.splitlines() if line.startswith("error:")]
            if r.returncode == 2 and len(errors) == 1 and path in errors[0]:
                tally["refused"] += 1
            elif r.returncode == 0 and r.stdout.replace(path, "FILE") == want:
                tally["identical"] += 1
            elif r.returncode == 0:
                tally["silently different"] += 1
                bad.append(f"c{k}: exit 0 with a different summary")
            elif r.returncode < 0:
                tally["crash"] += 1
                crashes.append(f"c{k}: signal {-r.returncode} {r.stderr.strip()[:120]}")
            else:
                tally["status 1"] += 1
                bad.append(f"c{k}: exit status {r.returncode}: {r.stderr.strip()[:200]}")
            os.remove(path)
    print(f"{n} damaged copies in {time.time() - t0:.1f} s: " + ", ".join(f"{v} {k}" for k, v in tally.items()))
    for b in bad[:20] + crashes[:20]:
        print("  " + b)
    # SIGTERM ends a command that does not watch the stop flag (here `perilune bench`) at once, 130.
    p = subprocess.Popen([binary, "bench"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(1.5)
    t0 = time.time()
    p.terminate()
    try:
        code = p.wait(timeout=5)
        took = time.time() - t0
        print(f"SIGTERM to perilune bench: exit {code} after {took:.2f} s")
        if code != 130 or took > 1.0:
            bad.append(f"perilune bench after SIGTERM: exit {code} in {took:.2f} s (expected 130 within 1 s)")
    except subprocess.TimeoutExpired:
        p.kill()
        bad.append("perilune bench did not end within 5 s of SIGTERM")
    if len(crashes) > allow * n:
        bad.append(f"{len(crashes)} crashes, more than {allow:.0%} of {n}")
        print(f"FAIL: {len(crashes)} crashes, more than the {allow:.0%} tolerated")
    return bad


def test_corrupted_files():
    bad = damaged_copies(os.environ["PERILUNE_BINARY"], 120, 0.02)
    assert not bad, "\n".join(bad[:20])


if __name__ == "__main__":
    import argparse
    cli = argparse.ArgumentParser(description="damaged copies of a finished results file through perilune summary")
    cli.add_argument("binary")
    cli.add_argument("n", type=int, nargs="?", default=120)
    cli.add_argument("--allow-crashes", type=float, default=0.0)
    o = cli.parse_args()
    sys.exit(1 if damaged_copies(o.binary, o.n, o.allow_crashes) else 0)

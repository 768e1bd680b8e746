#!/usr/bin/env python3
"""Damaged files never hang, crash or pass for good ones. Seeded copies of what Perilune reads
back, each with 1-8 random bits flipped (and, for a third of them, a random byte run overwritten),
given to the command that reads it:
  - a finished results file (the Figs. 13-14 quick map, ~110 kB) to `perilune summary`;
  - the same file to `perilune run --resume` (a finished file: the resumed file must equal it);
  - one of two shards of the same campaign to `perilune merge`;
  - the row journal of a run killed half-way (kill -9) to `perilune run --resume`;
  - a gravity-surrogate cache entry to a campaign that uses it.
Every outcome must be one of
  - refused: exit status 2 and one "error:" line naming the damaged file;
  - identical: exit status 0 and the output of the undamaged run (the summary's text, or the
    results file equal dataset for dataset, tests/python/results_digest.py);
never a signal, exit status 1 (or any other), more than 30 s, or exit 0 with a different output
(a silently different file). SIGTERM ends a command that does not watch the stop flag within a
second (130). The tally is printed per kind of file.
Run: ctest -R corrupted_files (pytest, PERILUNE_BINARY set: 300 damaged files), or by hand:
  corrupted_files.py PERILUNE_BINARY [--scale S]   (S x the default counts)"""
import os
import random
import shutil
import signal
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "python"))
from results_digest import differing  # noqa: E402

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
preset = os.path.join(root, "campaigns", "presets", "liu2022-fig13-14-lifetime-maps-quick.toml")
COUNTS = {"summary": 120, "resume": 60, "merge": 40, "journal": 60, "cache": 20}

# A campaign through a gravity surrogate small enough to build in a second (degree 8, a 40-60 km
# band), flown for half a day: the cache entry it leaves is what gets damaged.
SURROGATE = """[campaign]
name = "cache-probe"
max_days = 0.5
seed = 1
[epoch]
leap_seconds = "hold"
[orbit]
a_km = 1788.0
e = 0.001
i_deg = 50.0
[gravity]
degree = 8
degree_check = "accept"
surrogate = "grid"
surrogate_altitude_km = [40.0, 60.0]
surrogate_cache = "{cache}"
[integrator]
method = "stormer"
step_s = 20.0
[output]
trajectory_step_min = 60.0
"""


def damage(data, rng):
    d = bytearray(data)
    for _ in range(rng.randint(1, 8)):
        i = rng.randrange(len(d))
        d[i] ^= 1 << rng.randrange(8)
    if rng.random() < 1 / 3:  # a run of garbage bytes, as a bad sector or a torn copy leaves
        i = rng.randrange(len(d))
        for k in range(i, min(len(d), i + rng.randint(1, 64))):
            d[k] = rng.randrange(256)
    return bytes(d)


def run(cmd, **kw):
    try:
        return subprocess.run(cmd, capture_output=True, text=True, timeout=30, **kw)
    except subprocess.TimeoutExpired:
        return None


class Tally:
    def __init__(self):
        self.counts, self.bad = {}, []

    def add(self, kind, outcome, detail=""):
        self.counts.setdefault(kind, {}).setdefault(outcome, 0)
        self.counts[kind][outcome] += 1
        if outcome not in ("refused", "identical"):
            self.bad.append(f"{kind}: {outcome} {detail}")

    def classify(self, kind, r, damaged, same, tag):
        """refused / identical / the failure, from a finished command."""
        if r is None:
            return self.add(kind, "hang", tag + ": more than 30 s")
        errors = [line for line in r.stderr.splitlines() if line.startswith("error:")]
        if r.returncode == 2 and len(errors) == 1 and os.path.basename(damaged) in errors[0]:
            return self.add(kind, "refused")
        if r.returncode == 0:
            return self.add(kind, "identical") if same() else self.add(kind, "silently different", tag)
        if r.returncode < 0:
            return self.add(kind, "crash", f"{tag}: signal {-r.returncode} {r.stderr.strip()[-160:]}")
        return self.add(kind, f"status {r.returncode}", f"{tag}: {r.stderr.strip()[-200:]}")


def damaged_files(binary, scale=1.0):
    counts = {k: max(1, int(round(v * scale))) for k, v in COUNTS.items()}
    tally = Tally()
    t0 = time.time()
    with tempfile.TemporaryDirectory() as tmp:
        def path(*p):
            return os.path.join(tmp, *p)
        base = path("base.h5")
        subprocess.run([binary, "run", preset, "--out", base, "--progress", "none"], check=True, capture_output=True)
        want = subprocess.run([binary, "summary", base], capture_output=True, text=True).stdout.replace(base, "FILE")
        data = open(base, "rb").read()

        for k in range(counts["summary"]):
            f = path(f"s{k}.h5")
            open(f, "wb").write(damage(data, random.Random(k)))
            r = run([binary, "summary", f])
            tally.classify("summary", r, f, lambda: r.stdout.replace(f, "FILE") == want, f"copy {k}")
            os.remove(f)

        for k in range(counts["resume"]):
            f = path(f"r{k}.h5")
            open(f, "wb").write(damage(data, random.Random(1000 + k)))
            r = run([binary, "run", preset, "--out", f, "--resume", "--progress", "none", "--threads", "1"])
            tally.classify("resume", r, f, lambda: not differing(f, base)[0], f"copy {k}")
            for g in (f, f + ".journal", f + ".resume-source"):
                if os.path.exists(g):
                    os.remove(g)

        shards = [path("shard1.h5"), path("shard2.h5")]
        for i, s in enumerate(shards):
            subprocess.run([binary, "run", preset, "--out", s, "--shard", f"{i + 1}/2", "--progress", "none"], check=True, capture_output=True)
        shard1 = open(shards[0], "rb").read()
        for k in range(counts["merge"]):
            f, m = path(f"m{k}.h5"), path(f"merged{k}.h5")
            open(f, "wb").write(damage(shard1, random.Random(2000 + k)))
            r = run([binary, "merge", m, f, shards[1]])
            tally.classify("merge", r, f, lambda: not differing(m, base)[0], f"copy {k}")
            if r is not None and r.returncode != 0 and os.path.exists(m):
                tally.add("merge", "half-written output left", f"copy {k}")
            for g in (f, m):
                if os.path.exists(g):
                    os.remove(g)

        # A run killed half-way: its file and journal, the journal then damaged.
        killed = path("killed.h5")
        whole_time = time.time()
        subprocess.run([binary, "run", preset, "--out", path("whole.h5"), "--progress", "none", "--threads", "1"], check=True,
                       capture_output=True)
        whole_time = time.time() - whole_time
        for attempt in range(20):
            p = subprocess.Popen([binary, "run", preset, "--out", killed, "--overwrite", "--progress", "none", "--threads", "1",
                                  "--checkpoint-seconds", "0"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
            time.sleep(whole_time * (0.3 + 0.02 * attempt))
            p.send_signal(signal.SIGKILL)
            p.wait()
            if os.path.exists(killed + ".journal") and os.path.getsize(killed + ".journal") > 4096:
                break
        journal = open(killed + ".journal", "rb").read()
        kept = open(killed, "rb").read()
        for k in range(counts["journal"]):
            f = path(f"j{k}.h5")
            open(f, "wb").write(kept)
            open(f + ".journal", "wb").write(damage(journal, random.Random(3000 + k)))
            r = run([binary, "run", preset, "--out", f, "--resume", "--progress", "none", "--threads", "1"])
            tally.classify("journal", r, f + ".journal", lambda: not differing(f, base)[0], f"copy {k}")
            for g in (f, f + ".journal", f + ".resume-source"):
                if os.path.exists(g):
                    os.remove(g)

        cache = path("cache")
        toml = path("cache-probe.toml")
        open(toml, "w").write(SURROGATE.format(cache=cache))
        good = path("cache-good.h5")
        subprocess.run([binary, "run", toml, "--out", good, "--progress", "none"], check=True, capture_output=True)
        entries = [os.path.join(cache, e) for e in os.listdir(cache)]
        assert len(entries) == 1, entries
        entry = open(entries[0], "rb").read()
        for k in range(counts["cache"]):
            open(entries[0], "wb").write(damage(entry, random.Random(4000 + k)))
            out = path(f"c{k}.h5")
            r = run([binary, "run", toml, "--out", out, "--progress", "none"])
            tally.classify("cache", r, entries[0], lambda: not differing(out, good)[0], f"copy {k}")
            if os.path.exists(out):
                os.remove(out)
    total = sum(sum(c.values()) for c in tally.counts.values())
    print(f"{total} damaged files in {time.time() - t0:.1f} s:")
    for kind, c in tally.counts.items():
        print(f"  {kind:8s} " + ", ".join(f"{v} {o}" for o, v in sorted(c.items())))
    for b in tally.bad[:30]:
        print("  " + b)
    # SIGTERM ends a command that does not watch the stop flag (here `perilune bench`) at once, 130.
    p = subprocess.Popen([binary, "bench"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    time.sleep(1.5)
    t1 = time.time()
    p.terminate()
    try:
        code = p.wait(timeout=5)
        took = time.time() - t1
        print(f"SIGTERM to perilune bench: exit {code} after {took:.2f} s")
        if code != 130 or took > 1.0:
            tally.bad.append(f"perilune bench after SIGTERM: exit {code} in {took:.2f} s (expected 130 within 1 s)")
    except subprocess.TimeoutExpired:
        p.kill()
        tally.bad.append("perilune bench did not end within 5 s of SIGTERM")
    return tally.bad, total


def test_corrupted_files():
    bad, total = damaged_files(os.environ["PERILUNE_BINARY"])
    assert total >= 300
    assert not bad, "\n".join(bad[:30])


if __name__ == "__main__":
    import argparse
    cli = argparse.ArgumentParser(description="damaged copies of results files, journals and caches through the commands that read them")
    cli.add_argument("binary")
    cli.add_argument("--scale", type=float, default=1.0)
    o = cli.parse_args()
    bad, _ = damaged_files(o.binary, o.scale)
    sys.exit(1 if bad else 0)

"""The shared shape of the script tests, run under pytest: each check prints ok/FAIL with what it
checked, and finish() fails the test when any failed, listing them (pytest shows the printed lines
of a failing test). The perilune executable comes from PERILUNE_BINARY, which ctest sets."""
import os

failures = []


def perilune_binary():
    binary = os.environ.get("PERILUNE_BINARY")
    if not binary:
        raise RuntimeError("set PERILUNE_BINARY to the perilune executable (ctest sets it: ctest -R NAME)")
    return binary


def check(ok, what):
    print(("ok   " if ok else "FAIL ") + what)
    if not ok:
        failures.append(what)


def finish():
    found = list(failures)
    failures.clear()
    print("%d failure(s)" % len(found))
    assert not found, "%d check(s) failed:\n  " % len(found) + "\n  ".join(found)

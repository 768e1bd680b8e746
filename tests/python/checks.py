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


def mpirun(binary, args):
    """`mpirun --oversubscribe -n 3 BINARY ARGS` (rank 0 and two workers, run as root allowed), as
    CompletedProcess with text output; None when Open MPI is not installed."""
    import shutil
    import subprocess
    launcher = shutil.which("mpirun")
    if not launcher:
        print("skip MPI: no mpirun")
        return None
    env = dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1", OMPI_MCA_btl_vader_single_copy_mechanism="none")
    return subprocess.run([launcher, "--oversubscribe", "-n", "3", binary] + list(args), capture_output=True, text=True, env=env)

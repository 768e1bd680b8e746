#!/usr/bin/env python3
"""Every notebook in docs/examples is stored without outputs and executes without an error
(nbclient, Debian python3-nbclient and python3-ipykernel), each in a temporary copy of its folder
so its results/ stay out of the checkout. Run: ctest -R example_notebooks (pytest)"""
import glob
import os
import tempfile
import time

import nbformat
from nbclient import NotebookClient

root = os.path.abspath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))


def test_example_notebooks():
    books = sorted(glob.glob(os.path.join(root, "docs", "examples", "*.ipynb")))
    failures = []
    if len(books) < 4:
        failures.append(f"docs/examples holds {len(books)} notebooks, expected at least 4")
    os.environ["PERILUNE_ROOT"] = root
    os.environ.setdefault("MPLBACKEND", "Agg")
    os.environ.setdefault("PYDEVD_DISABLE_FILE_VALIDATION", "1")
    for path in books:
        name = os.path.basename(path)
        book = nbformat.read(path, as_version=4)
        stored = [c for c in book.cells if c.cell_type == "code" and (c.get("outputs") or c.get("execution_count"))]
        if stored:
            failures.append(f"{name}: stored with outputs (clear them)")
        with tempfile.TemporaryDirectory() as tmp:
            t0 = time.time()
            try:
                NotebookClient(book, timeout=600, kernel_name="python3", resources={"metadata": {"path": tmp}}).execute()
                print(f"ok   {name}: {len(book.cells)} cells in {time.time() - t0:.1f} s")
            except Exception as e:  # nbclient's CellExecutionError names the cell and the traceback
                failures.append(f"{name}: {e}")
                print(f"FAIL {name}: {e}")
    assert not failures, "\n".join(failures)

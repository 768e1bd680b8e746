#!/usr/bin/env python3
"""docs/reference/results-file.md holds, between its columns markers, exactly what
`perilune columns --kind <kind>` prints from each kind's column table.
Run: ctest -R docs_column_lists (pytest, PERILUNE_BINARY set)"""
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import perilune_binary  # noqa: E402

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def test_docs_column_lists():
    doc = open(os.path.join(root, "docs", "reference", "results-file.md")).read()
    kinds = re.findall(r"<!-- columns:(\w+) begin -->", doc)
    assert kinds, "no columns block in docs/reference/results-file.md"
    for kind in kinds:
        block = doc.split(f"<!-- columns:{kind} begin -->\n")[1].split(f"<!-- columns:{kind} end -->")[0]
        printed = subprocess.run([perilune_binary(), "columns", "--kind", kind], check=True, capture_output=True, text=True).stdout
        assert block == printed, (f"docs/reference/results-file.md: the {kind} column list differs from `perilune columns --kind {kind}`; "
                                  "paste its output between the markers")
        print(f"{kind}: docs column list matches the kind's table")

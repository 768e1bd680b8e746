#!/usr/bin/env python3
"""docs/results-format.md holds, between its columns markers, exactly what
`perilune columns --kind <kind>` prints from each kind's column table.
Usage: docs_columns.py PERILUNE_BINARY"""
import os
import re
import subprocess
import sys

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
doc = open(os.path.join(root, "docs", "results-format.md")).read()
kinds = re.findall(r"<!-- columns:(\w+) begin -->", doc)
assert kinds, "no columns block in docs/results-format.md"
for kind in kinds:
    block = doc.split(f"<!-- columns:{kind} begin -->\n")[1].split(f"<!-- columns:{kind} end -->")[0]
    printed = subprocess.run([sys.argv[1], "columns", "--kind", kind], check=True, capture_output=True, text=True).stdout
    if block != printed:
        sys.exit(f"docs/results-format.md: the {kind} column list differs from `perilune columns --kind {kind}`; "
                 "paste its output between the markers")
    print(f"{kind}: docs column list matches the kind's table")

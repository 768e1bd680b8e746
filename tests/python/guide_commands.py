#!/usr/bin/env python3
"""Every command of the user guide runs: each page of docs/guide (in the site's navigation order)
has its ```bash and ```python blocks run in order, as a user following the page would, in a
fresh folder that holds the checkout's campaigns/ (so `campaigns/presets/...` and `results/`
resolve as from the checkout's root), with `perilune` and `perilune-plot` on the path and the
package importable. A block fails the page when it exits non-zero (bash with -e -o pipefail).
```text blocks are shown, not run (set-up commands, and full-size runs that take hours).
Run: ctest -R guide_commands (pytest, PERILUNE_BINARY set)"""
import os
import re
import subprocess
import sys

import pytest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import perilune_binary  # noqa: E402

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BLOCK = re.compile(r"^```(bash|python)\n(.*?)^```", re.MULTILINE | re.DOTALL)


def guide_pages():
    """The guide's pages in the order of mkdocs.yml's navigation, then any other page of docs/guide."""
    nav = open(os.path.join(root, "mkdocs.yml")).read()
    listed = re.findall(r"(guide/[\w-]+\.md)", nav)
    others = sorted("guide/" + f for f in os.listdir(os.path.join(root, "docs", "guide")) if f.endswith(".md"))
    return listed + [p for p in others if p not in listed]


def test_every_guide_page_is_in_the_navigation():
    nav = open(os.path.join(root, "mkdocs.yml")).read()
    missing = [p for p in guide_pages() if p not in nav]
    assert not missing, "guide pages missing from mkdocs.yml's nav: " + ", ".join(missing)


@pytest.mark.parametrize("page", guide_pages())
def test_guide_page_commands_run(page, tmp_path):
    text = open(os.path.join(root, "docs", page)).read()
    blocks = BLOCK.findall(text)
    os.symlink(os.path.join(root, "campaigns"), tmp_path / "campaigns")
    env = dict(os.environ, PATH=os.path.dirname(perilune_binary()) + os.pathsep + os.path.join(root, "tools") + os.pathsep + os.environ["PATH"],
               PYTHONPATH=os.path.join(root, "python"), MPLBACKEND="Agg")
    for k, (language, code) in enumerate(blocks):
        command = ["bash", "-euo", "pipefail", "-c", code] if language == "bash" else ["/usr/bin/python3", "-c", code]
        r = subprocess.run(command, cwd=tmp_path, env=env, capture_output=True, text=True, timeout=600)
        print(f"--- {page} block {k + 1} ({language}), exit {r.returncode}\n{code}\n{r.stdout[-3000:]}{r.stderr[-3000:]}")
        assert r.returncode == 0, f"{page}: block {k + 1} ({language}) exited {r.returncode}:\n{code}\n{r.stderr[-2000:]}"

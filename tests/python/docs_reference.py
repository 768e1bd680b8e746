#!/usr/bin/env python3
"""The reference pages are the product's own output and the docs speak of the product as it is:
- docs/reference/campaign-keys.md is exactly `perilune keys --markdown`;
- no page of docs/, the README or a source comment refers to development sessions, rounds or
  issue numbers (history belongs in CHANGELOG.md), and nothing in the README or docs points
  outside the repository (../shared).
Run: ctest -R docs_reference (pytest, PERILUNE_BINARY set)"""
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from checks import perilune_binary  # noqa: E402

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def test_campaign_keys_page_is_the_commands_output():
    page = open(os.path.join(root, "docs", "reference", "campaign-keys.md")).read()
    printed = subprocess.run([perilune_binary(), "keys", "--markdown"], check=True, capture_output=True, text=True).stdout
    assert page == printed, "docs/reference/campaign-keys.md differs from `perilune keys --markdown`; regenerate it with that command"


def tracked(*patterns):
    out = subprocess.run(["git", "-C", root, "ls-files", *patterns], capture_output=True, text=True)
    if out.returncode != 0:  # not a git checkout (an unpacked source tree): walk it
        found = []
        for base, _, files in os.walk(root):
            if "/build" in base or "/.git" in base:
                continue
            found += [os.path.relpath(os.path.join(base, f), root) for f in files]
        return found
    return out.stdout.split()


HISTORY = re.compile(r"\b(session|round|issue) #?[0-9]", re.IGNORECASE)
# The pages and the README are held to the plain pattern (no word boundary: "around 20" reads as
# a round too, so a page says "between 20 and 30"); sources to the word.
HISTORY_IN_DOCS = re.compile(r"session [0-9]|round [0-9]|issue [0-9]", re.IGNORECASE)
SOURCE = (".md", ".cpp", ".hpp", ".py", ".sh", ".txt", ".toml", ".ipynb", ".yml", ".json", ".cmake")


def test_no_development_history_in_docs_or_sources():
    hits = []
    for rel in tracked():
        if rel == "CHANGELOG.md" or not rel.endswith(SOURCE) or rel.startswith("tests/golden/"):
            continue
        with open(os.path.join(root, rel), errors="replace") as fh:
            for n, line in enumerate(fh, 1):
                if (HISTORY_IN_DOCS if rel.startswith("docs/") or rel == "README.md" else HISTORY).search(line):
                    hits.append(f"{rel}:{n}: {line.strip()[:120]}")
    assert not hits, "development history outside CHANGELOG.md:\n  " + "\n  ".join(hits[:40])


def test_docs_point_inside_the_repository():
    hits = []
    for rel in tracked("README.md", "docs"):
        if not rel.endswith((".md", ".ipynb")):
            continue
        with open(os.path.join(root, rel), errors="replace") as fh:
            for n, line in enumerate(fh, 1):
                if "../shared" in line:
                    hits.append(f"{rel}:{n}: {line.strip()[:120]}")
    assert not hits, "links outside the repository:\n  " + "\n  ".join(hits)


def test_command_line_page_names_every_command_and_option():
    page = open(os.path.join(root, "docs", "reference", "command-line.md")).read()
    top = subprocess.run([perilune_binary(), "--help"], capture_output=True, text=True).stdout
    commands = re.findall(r"^  (\w+)\s{2,}", top.split("Subcommands:", 1)[1], re.MULTILINE)
    assert len(commands) >= 10, top
    missing = []
    for cmd in commands:
        head = f"## perilune {cmd}\n"
        if head not in page:
            missing.append(head.strip())
            continue
        section = page.split(head, 1)[1].split("\n## ", 1)[0]
        helptext = subprocess.run([perilune_binary(), cmd, "--help"], capture_output=True, text=True).stdout
        for option in sorted(set(re.findall(r"^\s+(--[a-z][a-z0-9-]*)", helptext, re.MULTILINE)) - {"--help"}):
            if option not in section:
                missing.append(f"perilune {cmd} {option}")
    assert not missing, "docs/reference/command-line.md lacks: " + ", ".join(missing)


def test_version_follows_the_changelog():
    changelog = open(os.path.join(root, "CHANGELOG.md")).read()
    released = re.findall(r"^## \[(\d+\.\d+\.\d+)\] - \d{4}-\d{2}-\d{2}$", changelog, re.MULTILINE)
    assert released, "CHANGELOG.md has no released section '## [X.Y.Z] - YYYY-MM-DD'"
    cmake = re.search(r"project\(perilune VERSION (\d+\.\d+\.\d+)", open(os.path.join(root, "CMakeLists.txt")).read()).group(1)
    printed = subprocess.run([perilune_binary(), "--version"], capture_output=True, text=True).stdout.strip()
    package = re.search(r'^__version__ = "([^"]+)"', open(os.path.join(root, "python", "perilune", "__init__.py")).read(), re.MULTILINE).group(1)
    assert released[0] == cmake == package and printed.endswith(cmake), (released[0], cmake, package, printed)

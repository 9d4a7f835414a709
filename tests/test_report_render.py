"""REPORT.md renders on GitHub: every Markdown table row has as many cells as its header (a `|` inside a
code span still splits a GitHub cell unless escaped), and every relative link points at a file of the
repository."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
SEPARATOR = re.compile(r"\s*\|?\s*:?-+:?\s*(\|\s*:?-+:?\s*)*\|?\s*")


def cells(line: str) -> list[str]:
    """A table row's cells as GitHub splits them: on every | not escaped by a backslash."""
    s = line.strip()
    s = s[1:] if s.startswith("|") else s
    s = s[:-1] if s.endswith("|") and not s.endswith("\\|") else s
    return re.split(r"(?<!\\)\|", s)


def bad_rows(text: str) -> list[tuple[int, int, int]]:
    """(line number, cells, header cells) of every row whose cell count differs from its header's."""
    lines, out, i = text.splitlines(), [], 0
    while i < len(lines):
        if lines[i].lstrip().startswith("|") and i + 1 < len(lines) and SEPARATOR.fullmatch(lines[i + 1]):
            n, j = len(cells(lines[i])), i + 2
            while j < len(lines) and lines[j].lstrip().startswith("|"):
                if len(cells(lines[j])) != n:
                    out.append((j + 1, len(cells(lines[j])), n))
                j += 1
            i = j
        else:
            i += 1
    return out


def test_the_checker_finds_a_split_cell():
    ok = "| a | b |\n|---|---|\n| `x \\| y` | 2 |\n"
    bad = "| a | b |\n|---|---|\n| `x | y` | 2 |\n"
    assert bad_rows(ok) == [] and bad_rows(bad) == [(3, 3, 2)]


@pytest.mark.parametrize("name", ["REPORT.md", "README.md"])
def test_every_table_row_has_its_headers_cell_count(name):
    assert bad_rows((ROOT / name).read_text()) == [], name


@pytest.mark.parametrize("name", ["REPORT.md", "README.md"])
def test_every_relative_link_exists(name):
    text = (ROOT / name).read_text()
    links = [
        m.group(1)
        for m in re.finditer(r"\]\(([^)\s]+)\)", text)
        if "://" not in m.group(1) and not m.group(1).startswith("#")
    ]
    missing = [link for link in links if not (ROOT / link.split("#")[0]).exists()]
    assert links and not missing, missing

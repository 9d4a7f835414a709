"""REPORT.md's hand-written text holds no measured number: every number in report/REPORT.src.md and in the
hand-written columns of report/deviations.csv is an input (a config value, a parameter default, the paper's
design, a pinned version), a reference (an equation, section, table, figure or READING number) or a small
count; a measured number is generated ({{fact}} or a generated block), so it can never go stale.  And the
assembled REPORT.md keeps its shape: every generated block between its begin and end markers, the bottom
line first, the body before the appendices under the word budget."""

from __future__ import annotations

import csv
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / "report" / "REPORT.src.md"
DEVIATIONS = ROOT / "report" / "deviations.csv"
NUMBER = re.compile(r"(?<![\w.^])[-+]?\d+(?:,\d{3})*(?:\.\d+)?(?:e[-+]?\d+)?(?![\w])")
# a number right after one of these words (or inside "(...)" as an equation number) is a reference
REFERENCE = re.compile(
    r"(?:eqs?\.?|Tables?|Figures?|[Ss]ections?|READING|Theorems?|Lemma|Remarks?|Assumptions?|Appendix|\[|\(|"
    r"and|-|/|,)\s*$"
)
SECTION = re.compile(r"[Ss]ections?\s*$")  # "Section 2.2" of the paper
SMALL = 20  # counts of things (paths, speeds, strategies, steps of a rule) and most references
CITATION = {"2025", "13", "649", "10.3390", "13040649"}  # the paper's year, volume(issue), article and doi
MAIN_BODY_WORDS = 6000


def _hand_text() -> list[tuple[str, str]]:
    """(where, text) of every hand-written line, without code, placeholders, markers and link targets."""
    out = []
    text = SRC.read_text()
    text = re.sub(r"```.*?```", "", text, flags=re.S)
    for i, line in enumerate(text.splitlines(), 1):
        out.append((f"REPORT.src.md:{i}", line))
    for r in csv.DictReader(DEVIATIONS.open()):
        for k, v in r.items():
            out.append((f"deviations.csv {r['id']} / {k}", v))
    clean = []
    for where, line in out:
        line = re.sub(r"<!--.*?-->", "", line)
        line = re.sub(r"`[^`]*`", "", line)  # code: formulas, commands, config keys and values
        line = re.sub(r'"[^"]*"', "", line)  # quotations of the paper
        line = re.sub(r"^#+ [\d.]+ ", "", line)  # a heading's section number
        line = re.sub(r"\{\{\w+\}\}", "", line)
        line = re.sub(r"\]\([^)]*\)", "]", line)  # link targets
        line = re.sub(r"\bD-[A-Z0-9]+\b|\b[CT]\d+\b|\bK2\b", "", line)  # ledger and deviation ids
        clean.append((where, line))
    return clean


def _inputs() -> set[str]:
    """Every number that is an input of the build: config values, parameter defaults, the paper's design
    columns (not its measured values), pinned versions."""
    found = set()
    for f in (ROOT / "conf").rglob("*.yaml"):
        found |= set(NUMBER.findall(f.read_text()))
    for f in (ROOT / "replication").rglob("*.py"):
        found |= set(re.findall(r"param\(\s*([-+\d.e]+)", f.read_text()))
    for r in csv.DictReader((ROOT / "data" / "paper_tables.csv").open()):
        found |= {r["speed"], r["table"]}
    found |= set(NUMBER.findall((ROOT / "requirements.lock").read_text()))
    return {_norm(x) for x in found}


def _norm(x: str) -> str:
    try:
        return repr(float(x.replace(",", "")))
    except ValueError:
        return x


def _allowed(token: str, before: str, inputs: set[str]) -> bool:
    t = token.lstrip("+-")
    if t in CITATION:
        return True
    if re.fullmatch(r"\d+", t.replace(",", "")) and int(t.replace(",", "")) <= SMALL:
        return True
    if re.fullmatch(r"\d+", t) and int(t) <= 60 and REFERENCE.search(before):
        return True
    if re.fullmatch(r"\d+\.\d+", t) and SECTION.search(before):
        return True
    return _norm(token) in inputs or _norm(t) in inputs


def test_the_hand_written_text_holds_no_measured_number():
    inputs = _inputs()
    bad = []
    for where, line in _hand_text():
        for m in NUMBER.finditer(line):
            if not _allowed(m.group(0), line[: m.start()], inputs):
                bad.append(f"{where}: {m.group(0)!r} in {line.strip()[:100]!r}")
    assert not bad, "numbers typed into the report's prose (generate them: {{fact}} or a block):\n" + "\n".join(bad)


def test_the_check_finds_a_typed_number():
    inputs = _inputs()
    assert not _allowed("28", "the proposed law fails in ", inputs)  # a count that is a result
    assert not _allowed("0.254", "median |log ratio| ", inputs)
    assert _allowed("0.035", "r = ", inputs)  # a parameter of Table 1 (conf/plant)
    assert _allowed("44", "(eq. ", inputs) and _allowed("3", "three ", inputs)


REPORT = ROOT / "REPORT.md"


@pytest.mark.skipif(not REPORT.exists(), reason="REPORT.md is built by make all")
def test_every_generated_block_is_marked_and_the_answer_comes_first():
    text = REPORT.read_text()
    names = re.findall(r"<!-- generated: (\w+) -->", SRC.read_text())
    begins = re.findall(r"<!-- begin generated: (\w+) -->", text)
    ends = re.findall(r"<!-- end generated: (\w+) -->", text)
    assert begins == ends == names, (begins, ends, names)
    assert text.index("begin generated: bottom_line") < text.index("## 1.")
    body = text.split("## Appendix A")[0]
    body = re.sub(r"<!--.*?-->", "", body)
    words = len(body.split())
    assert words < MAIN_BODY_WORDS, f"the body before the appendices has {words} words (aim: < {MAIN_BODY_WORDS})"

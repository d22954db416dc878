"""docs/correlation.md's statement table links every row to its robustness verdict over the
rotor's unknowns (issue 15, "docs/correlation.md links to it from every 'differs' row"), and
the column says what the robustness CSVs shipped in docs/figures say (so a re-run study whose
CSVs are shipped without re-writing the column fails here: `python scripts/assumption_report.py
--update-correlation` re-writes it)."""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def report():
    spec = importlib.util.spec_from_file_location("assumption_report", ROOT / "scripts" / "assumption_report.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def _statement_rows(report, text):
    _lines, _start, head, rows = report.statement_table(text)
    return head, [dict(zip(head, row)) for row in rows]


def test_every_statement_row_links_to_its_robustness_verdict(report):
    head, rows = _statement_rows(report, (ROOT / "docs" / "correlation.md").read_text())
    assert report.ROBUSTNESS_HEADER in head
    assert len(rows) == 53
    for row in rows:
        cell = row[report.ROBUSTNESS_HEADER]
        assert f"]({report.ROBUSTNESS_ANCHOR})" in cell, row["#"]
    # the anchor is a heading of docs/assumptions.md (GitHub's slug: lower case, spaces to '-',
    # punctuation dropped)
    slugs = {re.sub(r"[^a-z0-9 -]", "", h.lower()).replace(" ", "-")
             for h in re.findall(r"^#+ (.+)$", (ROOT / "docs" / "assumptions.md").read_text(), re.M)}
    assert report.ROBUSTNESS_ANCHOR.split("#")[1] in slugs


def test_the_column_is_what_the_shipped_robustness_csvs_give(report):
    shipped = {k: str(ROOT / v) for k, v in report.SHIPPED.items()}
    cells = report.robustness_cells(shipped["rigid"], shipped["elastic"], shipped["gap"])
    _head, rows = _statement_rows(report, (ROOT / "docs" / "correlation.md").read_text())
    for row in rows:
        assert row[report.ROBUSTNESS_HEADER] == cells[row["#"]], row["#"]


def test_update_correlation_adds_the_column_once_and_keeps_escaped_pipes(report, tmp_path):
    doc = tmp_path / "c.md"
    doc.write_text("intro\n\n| # | Fig. | seed statement | casrotor | evidence |\n|---|---|---|---|---|\n"
                   "| 0 | 6a | x | **agrees** | max \\|a - b\\| 0.1 |\n| 1 | 6a | y | **differs** |  |\n\nafter\n")
    cells = {"0": "agrees for all 3 rotors", "1": "differs for all 3 rotors"}
    once = report.update_correlation(str(doc), cells)
    doc.write_text(once)
    twice = report.update_correlation(str(doc), cells)
    assert once == twice  # idempotent: the column is rewritten, not appended again
    head, rows = _statement_rows(report, once)
    assert head[-1] == report.ROBUSTNESS_HEADER and len(head) == 6
    assert rows[0]["evidence"] == "max \\|a - b\\| 0.1" and rows[1]["evidence"] == ""
    assert [r[report.ROBUSTNESS_HEADER] for r in rows] == ["agrees for all 3 rotors", "differs for all 3 rotors"]
    assert once.endswith("after\n")


def test_short_cells_name_the_flipping_ends_and_the_rotor_count(report):
    row = {"robustness": "depends on lock_number", "counts": "agrees: 12; differs: 2; not computed: 1",
           "flips": "lock_number=4; polar_gyration_per_chord=0.3"}
    assert report._short(row) == "depends: lock_number=4, polar_gyration_per_chord=0.3 (14 rotors)"
    row = {"robustness": "differs for all sampled rotors (where computed)", "counts": "differs: 12; not computed: 2",
           "flips": ""}
    assert report._short(row) == "differs for all 12 rotors"


def test_combined_table_has_every_statement_and_the_halves(report):
    shipped = {k: str(ROOT / v) for k, v in report.SHIPPED.items()}
    table = report.combined_table(str(ROOT / "docs" / "correlation.md"), shipped["rigid"], shipped["elastic"],
                                  shipped["gap"], str(ROOT / "docs" / "figures" / "assumptions_elastic_flips.csv"))
    ids = [report._cells(ln)[0] for ln in table.strip().split("\n")[2:]]
    assert ids == [str(i) for i in range(53)] + ["10R", "21R"]

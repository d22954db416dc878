"""The shipped seed run with dynamic inflow (docs/figures/seed_dynamic_inflow) is consistent with
today's criteria: its statement tables, blade and each rotor lag mode, are what judging its
seed_figures.csv again gives (verdict and evidence). A change of the criteria, the curve
building or the split-pair flags that moves a verdict fails here until the tables (and
docs/correlation.md's dynamic-inflow section, written from them) are regenerated:

    casrotor figures --from-csv docs/figures/seed_dynamic_inflow/seed_figures.csv --out D
"""

import csv
from pathlib import Path

import pytest

from casrotor.seed.curves import curves_from_rows, read_results_csv, rotor_curve_sets
from casrotor.seed.statements import evaluate_statements

FOLDER = Path(__file__).resolve().parents[2] / "docs" / "figures" / "seed_dynamic_inflow"


@pytest.fixture(scope="module")
def rows():
    return read_results_csv(str(FOLDER / "seed_figures.csv"))


def _shipped(name):
    with open(FOLDER / name, newline="") as fh:
        return [(r["figure"], r["statement"], r["verdict"], r["evidence"]) for r in csv.DictReader(fh)]


def _judged(curves):
    return [(r["figure"], r["statement"], r["verdict"], r["evidence"]) for r in evaluate_statements(curves)]


def test_blade_statements_are_those_of_the_shipped_csv(rows):
    assert _judged(curves_from_rows(rows)) == _shipped("statements.csv")


@pytest.mark.parametrize("mode", ["lag-1 regressing", "lag-1 collective", "lag-1 progressing"])
def test_rotor_statements_are_those_of_the_shipped_csv(rows, mode):
    assert _judged(rotor_curve_sets(rows)[mode]) == _shipped(f"statements_rotor_{mode.replace(' ', '_')}.csv")

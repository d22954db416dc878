"""``casrotor figures --inflow dynamic`` (issue 18, items 4-5): the rotor's lag modes as an extra
curve set next to the isolated blade's, on a tiny subset (rigid flap-lag, refined linear theory,
theta0 = 3 deg, mu = 0 and 0.2, 12 x 3 mesh)."""

import csv
import json
from dataclasses import asdict

import pytest

from casrotor.seed import FigureSettings, curves_from_rows, run_figures
from casrotor.seed.branch import solve_branch
from casrotor.seed.curves import ROTOR_LAG_MODES, ROTOR_PREFIX, outcome_rows, rotor_curve_sets
from casrotor.seed.store import spec_id
from casrotor.sweep.executors import SerialExecutor

TINY = dict(branches=(("rigid-flap-lag", "linear"),), mus=(0.0, 0.2), collectives_deg=(3.0,), intervals=12)


def _rows(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    out = tmp_path_factory.mktemp("figs")
    quiet = dict(executor=SerialExecutor(), log=lambda s: None, formats=("png",))  # PDFs: other tests
    blade = solve_branch(FigureSettings.quick(**TINY).branch_specs()[0])   # the blade alone, no figures
    rotor = run_figures(str(out / "rotor"), FigureSettings.quick(**TINY, inflow="dynamic"), **quiet)
    return out, blade, rotor


def test_rotor_rows_curves_and_statements_are_written(runs):
    out, _, manifest = runs
    rows = _rows(out / "rotor" / "seed_figures.csv")
    labels = {r["label"] for r in rows}
    assert {ROTOR_PREFIX + m for m in ROTOR_LAG_MODES} <= labels and "lag-1" in labels
    sets = rotor_curve_sets(rows)
    assert set(sets) == set(ROTOR_LAG_MODES)
    for curves in sets.values():
        c = curves[("rigid-flap-lag", "linear", 3.0)]
        assert list(c.mu) == [0.0, 0.2] and c.n_failed == 0
    for m in ROTOR_LAG_MODES:
        stem = "statements_rotor_" + m.replace(" ", "_")
        assert (out / "rotor" / f"{stem}.md").is_file() and f"{stem}.csv" in manifest["files"]
    assert set(manifest["rotor_statements"]) == set(ROTOR_LAG_MODES)
    assert (out / "rotor" / "fig6.png").stat().st_size > 1000


def test_the_blade_curve_is_the_same_with_and_without_the_rotor(runs):
    """The rotor is solved from each converged blade point and must not disturb the blade's
    continuation: the isolated blade's lag-1 curve of both runs is the same computation
    (bit-identical up to the order of floating-point work, 1e-12 1/s)."""
    out, blade, _ = runs
    a = curves_from_rows(outcome_rows(blade))[("rigid-flap-lag", "linear", 3.0)]
    b = curves_from_rows(_rows(out / "rotor" / "seed_figures.csv"))[("rigid-flap-lag", "linear", 3.0)]
    assert abs(a.damping - b.damping).max() < 1e-12


def test_hover_rotor_lag_modes_are_near_the_blade(runs):
    """In hover the inflow couples the lag modes only weakly (docs/dynamic_inflow_correlation.md:
    |change| < 0.008 1/s at the seed's collectives): each rotor lag mode is within 0.02 1/s of
    the isolated blade and within 1e-3/rev of its frequency (the inflow lag splits the cyclic
    pair slightly; measured 1.6e-4/rev here)."""
    out, _, _ = runs
    rows = [r for r in _rows(out / "rotor" / "seed_figures.csv") if r["mu"] == "0.0"]
    by = {r["label"]: r for r in rows}
    blade = float(by["lag-1"]["damping_per_s"])
    for m in ROTOR_LAG_MODES:
        assert abs(float(by[ROTOR_PREFIX + m]["damping_per_s"]) - blade) < 0.02
        assert abs(float(by[ROTOR_PREFIX + m]["frequency_per_rev"]) - float(by["lag-1"]["frequency_per_rev"])) < 1e-3


def test_blade_only_branch_ids_do_not_change():
    """Branch files of runs before the rotor-level fields still resume: the blade-only spec's
    id has none of them."""
    spec = FigureSettings.quick(**TINY).branch_specs()[0]
    assert not {"inflow", "n_blades", "frame"} & set(json.loads(spec_id(asdict(spec))))
    rotor = FigureSettings.quick(**TINY, inflow="dynamic").branch_specs()[0]
    assert rotor.rotor_level and rotor.n_blades == 3 and spec_id(asdict(rotor)) != spec_id(asdict(spec))


def test_from_csv_refuses_rotor_level_options(tmp_path, capsys):
    from casrotor.cli.main import main
    (tmp_path / "in.csv").write_text("analysis,aero,theta0_deg,mu,label,damping_per_s,converged\n")
    assert main(["figures", "--from-csv", str(tmp_path / "in.csv"), "--inflow", "dynamic",
                 "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "--inflow does not apply here" in err

"""casrotor figures on a tiny subset (rigid flap-lag, refined linear theory, few mu points):
PNG/PDF for Figs. 6-10, tidy CSV, manifest, unconverged points as gaps, test-data overlay and
correlation. The test-data file here is SYNTHETIC (made-up numbers), as no measured data ship."""

import argparse
import csv
import json
import math
from pathlib import Path

import numpy as np
import pytest

from casrotor.errors import ConvergenceError
from casrotor.sweep.executors import SerialExecutor
from casrotor.seed import CSV_COLUMNS, FigureSettings, curves_from_rows, replot, run_figures
from casrotor.seed.curves import rotor_curve_sets

ROOT = Path(__file__).resolve().parents[2]
FIGS = ("fig6", "fig7", "fig8", "fig9", "fig10")
TINY = dict(branches=(("rigid-flap-lag", "linear"),), mus=(0.0, 0.2, 0.4))


def read_csv(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def test_cli_quick_subset_writes_figures_csv_and_manifest(tmp_path, capsys):
    from casrotor.cli.figures import register
    parser = argparse.ArgumentParser()
    register(parser.add_subparsers(dest="command"))
    out = tmp_path / "out"
    args = parser.parse_args(["figures", "--quick", "--serial", "--analyses", "rigid-flap-lag",
                              "--theories", "linear", "--out", str(out)])
    assert args.func(args) == 0
    for name in FIGS:
        for ext in ("png", "pdf"):
            f = out / f"{name}.{ext}"
            assert f.is_file() and f.stat().st_size > 1000, f
    rows = read_csv(out / "seed_figures.csv")
    assert tuple(rows[0].keys()) == CSV_COLUMNS
    lag = [r for r in rows if r["label"] == "lag-1"]
    assert sorted({(float(r["theta0_deg"]), float(r["mu"])) for r in lag}) == \
        [(t, m) for t in (0.0, 3.0) for m in (0.0, 0.1, 0.2, 0.3, 0.4, 0.5)]
    assert all(r["converged"] == "True" and math.isfinite(float(r["damping_per_s"])) for r in lag)
    assert {r["structure"] for r in rows} == {"rigid-flap-lag"} and {r["G"] for r in rows} == {""}
    assert {r["aero"] for r in rows} == {"linear"}
    assert all(float(r["alpha_s_deg"]) == 16.0 and float(r["coupling"]) == 0.0 for r in rows)
    m = json.loads((out / "manifest.json").read_text())
    for pkg in ("casrotor", "casadi", "numpy"):
        assert m["versions"][pkg]
    assert m["settings"]["intervals"] == 16 and m["settings"]["degree"] == 3
    assert m["settings"]["mus"] == [0.0, 0.1, 0.2, 0.3, 0.4, 0.5]
    assert m["wall_time_s"] > 0 and m["unconverged_points"] == 0
    assert len(m["branches"]) == 2 and m["executor"]["kind"] == "serial"
    assert "seed_figures.csv" in m["files"] and "fig10.pdf" in m["files"]
    assert "2 branches x 6 points" in capsys.readouterr().out


def test_unconverged_points_are_gaps_never_numbers(tmp_path, monkeypatch):
    import casrotor.sweep.continuation as sweep
    real = sweep.stability_point

    def failing(rotor, op, *a, **k):
        if 0.1 < op.mu < 0.3:
            raise ConvergenceError("synthetic failure for the test")
        return real(rotor, op, *a, **k)

    monkeypatch.setattr(sweep, "stability_point", failing)
    settings = FigureSettings.quick(collectives_deg=(3.0,), **TINY)
    m = run_figures(tmp_path, settings, executor=SerialExecutor(), log=lambda *_: None)
    assert m["unconverged_points"] == 1
    rows = read_csv(tmp_path / "seed_figures.csv")
    bad = [r for r in rows if float(r["mu"]) == 0.2]
    assert len(bad) == 1 and bad[0]["converged"] == "False" and bad[0]["label"] == "lag-1"
    assert bad[0]["damping_per_s"] == "" and bad[0]["frequency_per_rev"] == ""
    assert "synthetic failure" in bad[0]["message"]
    curve = curves_from_rows(rows)[("rigid-flap-lag", "linear", 3.0)]
    assert np.isnan(curve.damping[1]) and np.all(np.isfinite(curve.damping[[0, 2]]))
    assert curve.n_failed == 1
    # the branch went on from the last good orbit past the failure
    assert json.loads((tmp_path / "manifest.json").read_text())["branches"][0]["converged"] == 2


def test_synthetic_test_data_overlay_and_correlation(tmp_path):
    data = tmp_path / "synthetic.csv"
    data.write_text("# SYNTHETIC test data for this test only - not measurements\n"
                    "mu,theta0_deg,alpha_s_deg,R,rpm,damping_per_s,frequency_per_rev,source\n"
                    "0.0,0,16,0,1000,0.10,0.60,synthetic\n"
                    "0.1,0,16,0,1000,0.12,0.60,synthetic\n"
                    "0.3,0,16,0,1000,0.20,0.60,synthetic\n"
                    "0.2,0,10,0,1000,9.00,0.60,synthetic-other-tilt\n")
    settings = FigureSettings.quick(collectives_deg=(0.0,), **TINY)
    logs = []
    m = run_figures(tmp_path / "o", settings, executor=SerialExecutor(), data=data, log=logs.append)
    corr = read_csv(tmp_path / "o" / "correlation.csv")
    assert len(corr) == 1
    c = corr[0]
    assert (c["analysis"], c["aero"], float(c["theta0_deg"])) == ("rigid-flap-lag", "linear", 0.0)
    assert int(c["n_measured"]) == 3 and int(c["n_compared"]) == 3    # other tilt not matched
    assert c["sources"] == "synthetic"
    # the metrics are those of the interpolated predicted curve
    rows = read_csv(tmp_path / "o" / "seed_figures.csv")
    curve = curves_from_rows(rows)[("rigid-flap-lag", "linear", 0.0)]
    pred = np.interp([0.0, 0.1, 0.3], curve.mu, curve.damping)
    err = np.abs(pred - [0.10, 0.12, 0.20])
    assert float(c["mean_abs_error_per_s"]) == pytest.approx(err.mean())
    assert float(c["max_abs_error_per_s"]) == pytest.approx(err.max())
    assert c["trend_agrees"] in ("True", "False")
    assert m["test_data"]["points"] == 4 and m["correlation"][0]["n_compared"] == 3
    assert any("correlation rigid-flap-lag" in line for line in logs)
    # re-plotting the CSV with the data needs no solve and gives the same correlation
    m2 = replot(tmp_path / "o" / "seed_figures.csv", tmp_path / "re", settings, data=data,
            log=lambda *_: None)
    assert m2["correlation"][0]["mean_abs_error_per_s"] == pytest.approx(err.mean())
    assert (tmp_path / "re" / "fig9.png").is_file()


def test_settings_and_specs():
    full = FigureSettings.full()
    specs = full.branch_specs()
    assert len(specs) == 30 and len({s.key for s in specs}) == 30
    assert full.mus[0] == 0.0 and full.mus[-1] == pytest.approx(0.55) and len(full.mus) == 12
    g = {s.analysis: s.G for s in specs}
    assert g["flt-G0"] == 0.0 and g["flt-G1"] == 1.0 and g["modified-flt"] is None
    assert specs[0].aero == "dynamic-stall" and specs[-1].structure == "rigid-flap-lag"
    q = FigureSettings.quick()
    assert q.mus == (0.0, 0.1, 0.2, 0.3, 0.4, 0.5) and (q.intervals, q.degree) == (16, 3)
    from casrotor.errors import InputError
    with pytest.raises(InputError, match="unknown analysis"):
        FigureSettings(analyses=("rigid",))
    with pytest.raises(InputError, match="increasing"):
        FigureSettings(mus=(0.2, 0.1))


def test_seed_statements_are_judged_only_on_computed_curves():
    """SYNTHETIC curves: a rigid-blade curve that drops sharply after mu = 0.4."""
    from casrotor.seed import Curve, evaluate_statements, statements_markdown
    mu = np.round(np.arange(0.0, 0.551, 0.05), 10)
    d = np.where(mu <= 0.4, 0.1, 0.1 - 3.0 * (mu - 0.4))
    curves = {("rigid-flap-lag", "linear", 0.0): Curve("rigid-flap-lag", "linear", 0.0, mu, d,
                                                       np.full_like(mu, 0.6), np.full_like(mu, 0.004))}
    rows = evaluate_statements(curves)
    first = rows[0]
    assert first["figure"] == "6a" and "sharp decrease" in first["statement"]
    assert first["verdict"] == "agrees" and first["max_mesh_change_per_s"] == pytest.approx(0.004)
    verdicts = {r["verdict"] for r in rows}
    assert verdicts <= {"agrees", "differs", "not computed", "needs test data", "mechanism, not checked"}
    assert sum(r["verdict"] in ("agrees", "differs") for r in rows) == 1   # only what was computed
    assert any(r["verdict"] == "needs test data" for r in rows)
    # a gap where the statement looks is "not computed", never a verdict
    gapped = dict(curves)
    d2 = d.copy()
    d2[mu > 0.4] = np.nan
    gapped[("rigid-flap-lag", "linear", 0.0)] = Curve("rigid-flap-lag", "linear", 0.0, mu, d2, d2, d2)
    assert evaluate_statements(gapped)[0]["verdict"] == "not computed"
    md = statements_markdown(rows)
    assert md.count("\n") == len(rows) + 2 and "\\|" not in md.splitlines()[0]


def test_converged_point_without_a_lag_mode_is_a_gap():
    base = {"analysis": "flt-G0", "aero": "linear", "theta0_deg": "3.0", "converged": "True",
            "frequency_per_rev": "0.6", "accuracy_per_s": "", "tracking": "ok"}
    rows = [base | {"mu": "0.0", "label": "lag-1", "damping_per_s": "0.1"},
            base | {"mu": "0.1", "label": "flap-1", "damping_per_s": "20"},   # no lag-1 here
            base | {"mu": "0.2", "label": "lag-1", "damping_per_s": "0.2"}]
    c = curves_from_rows(rows)[("flt-G0", "linear", 3.0)]
    np.testing.assert_array_equal(c.mu, [0.0, 0.1, 0.2])
    assert np.isnan(c.damping[1]) and c.tracking[1] == "no mode labelled lag-1"


def test_split_lag_pair_keeps_the_less_stable_half():
    """SYNTHETIC rows: at mu = 0.5 the lag pair has split into two real multipliers (both at
    0.5/rev); the labelling calls the more damped one lag-1, the figure also shows the other."""
    base = {"analysis": "flt-G1", "aero": "linear", "theta0_deg": "3.0", "converged": "True",
            "accuracy_per_s": "", "tracking": "ok"}
    rows = [base | {"mu": "0.4", "label": "lag-1", "damping_per_s": "-0.1", "frequency_per_rev": "0.55"},
            base | {"mu": "0.4", "label": "lag-2", "damping_per_s": "5.0", "frequency_per_rev": "6.4"},
            base | {"mu": "0.5", "label": "lag-1", "damping_per_s": "1.5", "frequency_per_rev": "0.5"},
            base | {"mu": "0.5", "label": "lag-2", "damping_per_s": "-1.7", "frequency_per_rev": "0.5"}]
    c = curves_from_rows(rows)[("flt-G1", "linear", 3.0)]
    assert np.isnan(c.partner[0]) and c.partner[1] == -1.7


def test_jit_setting_reaches_each_branch_collocation():
    from casrotor.seed.branch import branch_method
    assert FigureSettings.quick().jit is False
    specs = FigureSettings.quick(jit=True, **TINY).branch_specs()
    assert specs and all(s.jit for s in specs)
    assert branch_method(specs[0]).jit is True
    assert branch_method(FigureSettings.quick(**TINY).branch_specs()[0]).jit is False


def test_reproduce_script_replots_a_csv_without_solving(tmp_path):
    """scripts/reproduce_seed_figures.py on SYNTHETIC rows: --from-csv redraws, no solve."""
    import runpy
    from casrotor.io import write_csv
    row = {c: "" for c in CSV_COLUMNS} | {
        "analysis": "rigid-flap-lag", "structure": "rigid-flap-lag", "aero": "linear",
        "theta0_deg": "0.0", "alpha_s_deg": "16.0", "coupling": "0.0", "label": "lag-1",
        "frequency_per_rev": "0.6", "converged": "True", "tracking": "ok"}
    rows = [row | {"mu": str(mu), "damping_per_s": str(0.1 + mu)} for mu in (0.0, 0.1, 0.2)]
    write_csv(tmp_path / "in.csv", rows, CSV_COLUMNS)
    script = runpy.run_path(str(ROOT / "scripts" / "reproduce_seed_figures.py"))
    out = tmp_path / "out"
    assert script["main"](["--quick", "--from-csv", str(tmp_path / "in.csv"), "--out", str(out)]) == 0
    assert (out / "fig6.png").is_file() and (out / "statements.csv").is_file()
    assert read_csv(out / "seed_figures.csv") == read_csv(tmp_path / "in.csv")


def test_rotor_split_lag_pair_marks_every_rotor_lag_mode_of_the_point():
    """SYNTHETIC rotor rows: at mu = 0.5 two rotor lag modes are locked at 0.5/rev (a split pair,
    real multipliers) while the regressing mode sits 4e-4 /rev off the lock; every rotor lag
    curve gets a partner there (no fixed-frame name is defined through a split), none at 0.4
    where all three modes are near 0.55/rev but none is locked."""
    base = {"analysis": "flt-G0", "aero": "linear", "theta0_deg": "3.0", "converged": "True",
            "accuracy_per_s": "", "tracking": "ok"}
    modes = {"0.4": [("regressing", "0.32", "0.5497"), ("collective", "0.25", "0.5492"),
                     ("progressing", "0.08", "0.5493")],
             "0.5": [("regressing", "1.6", "0.5003774"), ("progressing", "-1.8", "0.5000000000000004")]}
    rows = [base | {"mu": mu, "label": f"rotor lag-1 {name}", "damping_per_s": d, "frequency_per_rev": f}
            for mu, ms in modes.items() for name, d, f in ms]
    rows.append(base | {"mu": "0.5", "label": "rotor lag-2 progressing", "damping_per_s": "1.4",
                        "frequency_per_rev": "0.5000000000000004"})
    # a locked pair of the lag-2 family alone (near 10 /rev) is no split of the first lag mode
    rows += [base | {"mu": "0.4", "label": f"rotor lag-{n} progressing", "damping_per_s": "12.3",
                     "frequency_per_rev": "10.0"} for n in (2, 3)]
    sets = rotor_curve_sets(rows)
    prog = sets["lag-1 progressing"][("flt-G0", "linear", 3.0)]
    reg = sets["lag-1 regressing"][("flt-G0", "linear", 3.0)]
    assert np.isnan(prog.partner[0]) and prog.partner[1] == 1.4   # its locked other half
    assert np.isnan(reg.partner[0]) and reg.partner[1] == 1.4     # named by proximity: marked too
    assert "lag-1 collective" in sets and np.isnan(sets["lag-1 collective"][("flt-G0", "linear", 3.0)].damping[1])
    # the curve's own locked mode the more damped half: its partner is the other, less damped one
    own = [dict(r) for r in rows]
    for r in own:
        if r["mu"] == "0.5" and r["label"] == "rotor lag-1 progressing":
            r["damping_per_s"] = "2.0"
    prog = rotor_curve_sets(own)["lag-1 progressing"][("flt-G0", "linear", 3.0)]
    assert prog.damping[1] == 2.0 and prog.partner[1] == 1.4


def test_shipped_dynamic_inflow_run_flags_rotor_splits_where_the_blade_splits():
    """The shipped seed run with dynamic inflow (docs/figures/seed_dynamic_inflow): the rotor
    points flagged as split are exactly those where the isolated blade has a split lag pair."""
    from pathlib import Path
    from casrotor.seed.curves import read_results_csv
    path = Path(__file__).resolve().parents[2] / "docs/figures/seed_dynamic_inflow/seed_figures.csv"
    rows = read_results_csv(str(path))
    blade = {(k, float(m)) for k, c in curves_from_rows(rows).items()
             for m, p in zip(c.mu, c.partner) if np.isfinite(p)}
    rotor = {(k, float(m)) for cs in rotor_curve_sets(rows).values() for k, c in cs.items()
             for m, p in zip(c.mu, c.partner) if np.isfinite(p)}
    assert blade and rotor == blade


def test_a_window_short_of_grid_points_is_told_apart_from_a_short_solution():
    """SYNTHETIC curve on the assumption study's coarse grid (0, 0.15, 0.3, 0.45, 0.55): the
    window 0.25..0.4 holds one grid point (a grid gap, its own message); 0.4..0.55 holds two, one
    unconverged (the solution's gap, query.SHORT_SOLUTION, which verdict_robustness looks for)."""
    from casrotor.seed.statements.query import SHORT_SOLUTION, CurveQuery, NotComputed
    base = {"analysis": "flt-G0", "aero": "linear", "theta0_deg": "3.0", "label": "lag-1",
            "frequency_per_rev": "0.6", "accuracy_per_s": "", "tracking": "ok"}
    rows = [base | {"mu": mu, "damping_per_s": d, "converged": ok}
            for mu, d, ok in (("0.0", "0.1", "True"), ("0.15", "0.2", "True"), ("0.3", "0.3", "True"),
                              ("0.45", "0.2", "True"), ("0.55", "", "False"))]
    q = CurveQuery(curves_from_rows(rows))
    c = q.c("flt-G0", "linear", 3.0)
    with pytest.raises(NotComputed, match="the mu grid has 1 point"):
        q.window(c, 0.25, 0.4)
    with pytest.raises(NotComputed, match=SHORT_SOLUTION):
        q.window(c, 0.4, 0.55)
    assert len(q.window(c, 0.0, 0.3)[0]) == 3

"""``casrotor sweep --rotor-level --inflow dynamic`` (issue 18, item 5): the whole rotor along mu,
rows named in the fixed frame, the inflow orbit in its own CSV, resumable, and one-line refusals
of the combinations that are not supported. Rigid blade, linear theory, a 12 x 4 mesh (4
intervals per passage): cheap, and what is checked (names, frame relations, hover symmetry,
the same numbers as the point command) does not depend on the mesh."""

import csv
import json
import os

import pytest

from casrotor.cli.main import main

TINY = ["sweep", "--rotor-level", "--inflow", "dynamic", "--theta0", "3", "--intervals", "12", "--no-progress"]


def _rows(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


@pytest.fixture(scope="module")
def swept(tmp_path_factory):
    out = tmp_path_factory.mktemp("rotor_sweep")
    assert main(TINY + ["--mu", "0,0.2", "--out", str(out)]) == 0
    return out


def test_rows_carry_the_fixed_frame_names_and_both_frequencies(swept):
    rows = _rows(swept / "sweep.csv")
    for mu in ("0.0", "0.2"):
        lag = {r["label"]: r for r in rows if r["mu"] == mu and r["label"].startswith("lag-1 ")}
        assert set(lag) == {"lag-1 regressing", "lag-1 collective", "lag-1 progressing"}
        assert all(r["converged"] == "True" and r["n_blades"] == "3" and r["inflow"] == "dynamic" for r in lag.values())
        nu = {k: float(r["frequency_per_rev"]) for k, r in lag.items()}
        w = {k: float(r["fixed_frequency_per_rev"]) for k, r in lag.items()}
        # the frame relations of docs/theory/rotor_level.md ("Mode names"), nu < 1: exact by
        # construction of the names from one exponent (round-off of the CSV's 17 digits)
        assert w["lag-1 regressing"] == pytest.approx(1 - nu["lag-1 regressing"], abs=1e-12)
        assert w["lag-1 progressing"] == pytest.approx(1 + nu["lag-1 progressing"], abs=1e-12)
        assert w["lag-1 collective"] == pytest.approx(nu["lag-1 collective"], abs=1e-12)


def test_inflow_orbit_csv_holds_every_point_and_is_steady_and_uniform_in_hover(swept):
    orbit = _rows(swept / "inflow_orbit.csv")
    assert {r["mu"] for r in orbit} == {"0.0", "0.2"}
    hover = [r for r in orbit if r["mu"] == "0.0"]
    lam0 = [float(r["lambda_0"]) for r in hover]
    # hover: an equilibrium of the time-invariant multiblade system (spread is solver round-off)
    assert max(lam0) - min(lam0) < 1e-9 and min(lam0) > 0
    assert max(abs(float(r["lambda_c"])) + abs(float(r["lambda_s"])) for r in hover) < 1e-9
    fwd = [r for r in orbit if r["mu"] == "0.2"]
    assert max(abs(float(r["lambda_c"])) for r in fwd) > 1e-3   # the skewed wake's fore-aft gradient


def test_the_sweep_point_is_the_stability_point(swept, capsys):
    """The branch starts each rotor point from the continued blade orbit; the converged rotor
    point must not depend on that start: the stability command's JSON at mu = 0.2 gives the same
    lag damping (to the IPOPT tolerance 1e-10 on the equations; 1e-7 1/s allows for it)."""
    capsys.readouterr()
    assert main(["stability", "--inflow", "dynamic", "--intervals", "12", "--mu", "0.2", "--theta0", "3",
                 "--json"]) == 0
    point = {m["name"]: m["damping_per_s"] for m in json.loads(capsys.readouterr().out)["modes"]}
    rows = _rows(swept / "sweep.csv")
    for r in rows:
        if r["mu"] == "0.2" and r["label"].startswith("lag-1 "):
            assert float(r["damping_per_s"]) == pytest.approx(point[r["label"]], abs=1e-7)


def test_resume_solves_nothing_twice(swept, capsys):
    before = _rows(swept / "sweep.csv")
    capsys.readouterr()
    assert main(TINY + ["--mu", "0,0.2", "--out", str(swept), "--resume"]) == 0
    assert _rows(swept / "sweep.csv") == before
    state = json.loads((swept / "sweep_state.json").read_text())
    assert state["done"] == {"theta0=3": [0.0, 0.2]} and state["settings"]["rotor_level"] is True


@pytest.mark.parametrize("extra, words", [
    (["--frame", "twisted", "--inflow", "uniform"], "--frame twisted needs --inflow dynamic"),
    (["--frame", "twisted", "--blades", "4"], "odd number of blades"),
    (["--frame", "twisted", "--method", "shooting"], "collocation route"),
])
def test_unsupported_combinations_are_refused_in_one_line(tmp_path, capsys, extra, words):
    args = ["sweep", "--rotor-level", "--inflow", "dynamic", "--mu", "0", "--out", str(tmp_path / "x")]
    args = [a for a in args if a not in ("--inflow", "dynamic")] + (["--inflow", "dynamic"]
                                                                    if "--inflow" not in extra else []) + extra
    capsys.readouterr()
    assert main(args) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and words in err
    assert not os.path.exists(tmp_path / "x" / "sweep.csv")


def test_rotor_level_options_without_the_rotor_level_are_refused(tmp_path, capsys):
    capsys.readouterr()
    assert main(["sweep", "--blades", "4", "--mu", "0", "--out", str(tmp_path / "y")]) == 2
    assert "--blades does not apply here" in capsys.readouterr().err

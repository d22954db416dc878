"""Trim, exact sensitivities and the stability boundary of the whole rotor
(casrotor.rotorsystem.design; ``trim``, ``sensitivity``, ``boundary`` and ``bench`` with
--rotor-level / --inflow dynamic), on the rigid blade with linear theory, mu = 0.2, a 24 x 4
mesh (the command paths and their independent checks, not the accuracy of the mesh)."""

import json
import math

import numpy as np
import pytest

from casrotor.blade.spec import BladeSpec
from casrotor.cli.main import main
from casrotor.design.trim import Trim, trim_point
from casrotor.periodic.collocation import Collocation
from casrotor.rotor import load_rotor
from casrotor.rotor.operating import OperatingPoint
from casrotor.rotorsystem.design import rotor_boundary, rotor_sensitivity_point, rotor_trim_point
from casrotor.rotorsystem.stability import rotor_stability_point

ROTOR = load_rotor()
OP = OperatingPoint.from_degrees(mu=0.2, theta0_deg=3.0, alpha_s_deg=16.0)
METHOD = Collocation(intervals=24, degree=4)
MESH = ["--mu", "0.2", "--intervals", "12"]   # the commands' paths: a coarser mesh than the library tests


@pytest.mark.parametrize("kind", ["thrust", "moment"])
def test_uniform_inflow_rotor_trim_is_the_blade_trim(kind):
    """Under uniform momentum inflow the rotor is N copies of the blade, so its trimmed controls
    are the isolated blade's (to the solver tolerance; 1e-8 rad is 6e-7 deg)."""
    trim = Trim(kind, ct=0.004)
    rotor = rotor_trim_point(ROTOR, OP, trim, n_blades=3, inflow="uniform", method=METHOD)
    blade = trim_point(ROTOR, OP, trim, BladeSpec(), method=METHOD)
    for c in ("theta0", "theta1c", "theta1s"):
        assert abs(rotor.controls[c] - blade.controls[c]) < 1e-8
    assert abs(rotor.mode("lag-1 regressing").damping_per_s - blade.lag_mode.damping_per_s) < 1e-7


@pytest.mark.parametrize("kind", ["thrust", "moment"])
def test_dynamic_inflow_trim_holds_when_solved_untrimmed_at_its_controls(kind):
    """The trimmed rotor's controls, given to the untrimmed rotor point: the same thrust (1e-8:
    the dense-sample mean against the quadrature the trim closes, both on the same orbit) and
    the same lag damping (1e-8 1/s, two solves of the same equations). Dynamic inflow moves
    the controls off the isolated blade's (its cyclic inflow); by at least 0.01 deg here."""
    res = rotor_trim_point(ROTOR, OP, Trim(kind, ct=0.004), n_blades=3, inflow="dynamic", method=METHOD)
    assert abs(res.trim_residuals["thrust_coefficient_error"]) < 1e-9
    free = Trim(kind, ct=0.004).free
    moved = max(abs(res.controls[c] - res.blade_controls[c]) for c in free)
    assert math.degrees(moved) > 0.01
    check = rotor_stability_point(ROTOR, OP.with_(**res.controls), n_blades=3, inflow="dynamic",
                                  frame="multiblade", method=METHOD)
    assert abs(check.mean_loads[0] - 0.004) < 1e-8
    assert abs(check.mode("lag-1 regressing").damping_per_s - res.mode("lag-1 regressing").damping_per_s) < 1e-8
    if kind == "moment":
        assert abs(res.trim_residuals["beta_1c"]) < 1e-9 and abs(res.trim_residuals["beta_1s"]) < 1e-9


def test_rotor_sensitivity_against_central_differences_of_rotor_solves():
    """Exact d damping / d theta0 of the three lag modes against central differences of the
    untrimmed rotor point at theta0 +- 1e-4 rad (truncation ~1e-8 relative, solver tolerance
    1e-8 / 2e-4 = 5e-5 1/s per rad at worst: 1e-4 relative allows both)."""
    sens = rotor_sensitivity_point(ROTOR, OP, ("theta0",), n_blades=3, inflow="dynamic", method=METHOD)
    h = 1e-4
    sides = [rotor_stability_point(ROTOR, OP.with_(theta0=OP.theta0 + s * h), n_blades=3, inflow="dynamic",
                                   frame="multiblade", method=METHOD) for s in (1, -1)]
    for name in ("lag-1 regressing", "lag-1 collective", "lag-1 progressing"):
        fd = (sides[0].mode(name).damping_per_s - sides[1].mode(name).damping_per_s) / (2 * h)
        exact = sens.mode(name).d_damping["theta0"]
        assert abs(exact - fd) <= 1e-4 * max(abs(fd), 1e-2), (name, exact, fd)
    assert sens.sensitivity.checks["residual_at_solution"] < 1e-8


def test_rotor_boundary_damping_is_the_margin_at_the_value():
    """Newton's value, solved again as a plain rotor point: the lag-1 regressing damping equals
    the margin (1e-7 1/s: the Newton tolerance 1e-9 plus the solver's)."""
    b = rotor_boundary(ROTOR, OP, "theta0", 0.3, mode="lag-1 regressing", n_blades=3, inflow="dynamic",
                       method=METHOD)
    check = rotor_stability_point(ROTOR, OP.with_(theta0=b.value), n_blades=3, inflow="dynamic",
                                  frame="multiblade", method=METHOD)
    assert abs(check.mode("lag-1 regressing").damping_per_s - 0.3) < 1e-7
    assert b.converged and b.iterations >= 2


def test_trim_command_rotor_level_json(capsys):
    assert main(["trim", "--inflow", "dynamic", "--ct", "0.004", "--json"] + MESH) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["inflow"] == "dynamic" and out["frame"] == "multiblade" and out["trim"] == "thrust"
    # the closure holds to the solver; the reported C_T is the mean of the dense samples (a
    # report, exact only to the sampling: 6.8e-8 off on this 12-interval mesh), so 1e-6
    assert abs(out["trim_residuals"]["thrust_coefficient_error"]) < 1e-9
    assert abs(out["thrust_coefficient"] - 0.004) < 1e-6
    assert {"lag-1 regressing", "lag-1 collective", "lag-1 progressing"} <= {m["name"] for m in out["modes"]}
    assert "theta0" in out["isolated_blade_controls_deg"]
    # stability --trim at the rotor level is the same command
    assert main(["stability", "--rotor-level", "--inflow", "dynamic", "--ct", "0.004", "--trim", "thrust",
                 "--json"] + MESH) == 0
    again = json.loads(capsys.readouterr().out)
    assert abs(again["theta0_deg"] - out["theta0_deg"]) < 1e-9


def test_sensitivity_command_rotor_level_with_check(capsys):
    assert main(["sensitivity", "--inflow", "dynamic", "--wrt", "theta0", "--check", "--json"] + MESH) == 0
    out = json.loads(capsys.readouterr().out)
    errs = out["finite_difference_relative_errors"]["theta0"]
    lag = [n for n in errs if n.startswith("lag-1")]
    assert len(lag) == 3 and all(errs[n] < 1e-4 for n in lag)     # as in the library test above


def test_boundary_command_rotor_level(capsys):
    assert main(["boundary", "--inflow", "dynamic", "--margin", "0.3", "--start", "7.9", "--json"] + MESH) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["mode"] == "lag-1 regressing" and out["rotor_level"] is True
    assert 3.0 < out["value"] < 15.0 and abs(out["damping_per_s"] - 0.3) < 1e-8


def test_bench_rotor_level_row(tmp_path, capsys):
    """bench --inflow dynamic: the collocation case is the rotor point (15 rotor states for the
    rigid blade's 4, three blades: 3 x 4 + 3)."""
    csv = tmp_path / "b.csv"
    assert main(["bench", "--quick", "--structures", "rigid-flap-lag", "--methods", "collocation", "--inflow",
                 "dynamic", "--csv", str(csv), "--no-plot"]) == 0
    text = csv.read_text().splitlines()
    head, row = text[0].split(","), text[1].split(",")
    assert row[head.index("n_x")] == "15" and row[head.index("error")] == ""
    assert (row[head.index("inflow")], row[head.index("blades")]) == ("dynamic", "3")


@pytest.mark.parametrize("argv, word", [
    ("trim --ct 0.004 --blades 4", "--blades"),                          # without the rotor level
    ("trim --ct 0.004 --rotor-level --frame twisted", "twisted"),       # no trim unknowns there
    ("sensitivity --inflow dynamic --frame twisted", "twisted"),
    ("sensitivity --inflow dynamic --wrt lock_number", "lock_number"),   # not a rotor-model parameter
    ("sensitivity --frame blade", "--frame"),
    ("boundary --inflow dynamic --over mu --values 0.2,0.3", "--over"),
    ("boundary --inflow dynamic --bisect 1,3", "--bisect"),
    ("boundary --inflow dynamic --mode lag-1", "multiblade"),            # a blade label at the rotor level
    ("boundary --inflow uniform --rotor-level --mode inflow-1_cyclic", "--mode"),
    ("boundary --inflow dynamic --param lock_number", "lock_number"),
    ("bench --blades 4", "--blades"),
    ("bench --inflow dynamic --methods scipy", "scipy"),
    ("bench --inflow dynamic --blades 2", "--blades"),
    ("bench --inflow steady", "--inflow"),
])
def test_rotor_level_options_refused_in_one_line(argv, word, capsys, tmp_path):
    argv = argv.split() + (["--csv", str(tmp_path / "b.csv")] if argv.startswith("bench") else [])
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and word in err and "Traceback" not in err

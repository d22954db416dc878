"""Accuracy certificates over every discretisation (casrotor.blade.certificate): a coarse time
mesh, a coarse spanwise quadrature and a single-mode blade are each caught and refined to the
right damping; an unreachable tolerance gives a flagged (uncertified) result and exit 4."""

import pytest

from casrotor.blade.model import SpanwiseMesh
from casrotor.blade.spec import BladeSpec
from casrotor.blade.stability import stability_point
from casrotor.cli.main import main
from casrotor.periodic.collocation import Collocation
from casrotor.rotor import load_rotor
from casrotor.rotor.operating import OperatingPoint

ROTOR = load_rotor()
OP = OperatingPoint.from_degrees(mu=0.3, alpha_s_deg=16.0, theta0_deg=3.0)


def _kinds(res):
    return {d["kind"]: d for d in res.accuracy["discretisations"]}


def test_coarse_time_mesh_is_refined_to_the_right_damping():
    coarse = stability_point(ROTOR, OP, method=Collocation(intervals=4, degree=2))
    res = stability_point(ROTOR, OP, method=Collocation(intervals=4, degree=2), tol=1e-4)
    # the time-mesh reference on the quadrature the certificate ended on
    reference = stability_point(ROTOR, OP, res.blade, method=Collocation(intervals=80, degree=5))
    reference = reference.lag_mode.damping_per_s
    assert abs(stability_point(ROTOR, OP, res.blade, method=Collocation(intervals=4, degree=2))
               .lag_mode.damping_per_s - reference) > 1e-3                  # wrong on its own
    assert coarse.accuracy.get("certified") is None                          # no tol: no claim
    assert res.accuracy["certified"] is True
    assert res.accuracy["damping_error_estimate_per_s"] <= 1e-4
    assert abs(res.lag_mode.damping_per_s - reference) < 1e-4            # and the estimate is honest
    assert res.orbit.method.intervals > 4
    assert set(_kinds(res)) == {"time", "spanwise"}                       # rigid blade: no modes


def test_coarse_spanwise_quadrature_is_caught_and_refined():
    blade = BladeSpec(mesh=SpanwiseMesh(elements=2, points=1))
    res = stability_point(ROTOR, OP, blade, tol=1e-3)
    # converged quadrature: 10 elements x 6 Gauss points (reference.md sec. 6: 1e-14 converged)
    converged = stability_point(ROTOR, OP, BladeSpec(mesh=SpanwiseMesh(10, 6))).lag_mode.damping_per_s
    plain = stability_point(ROTOR, OP, blade).lag_mode.damping_per_s
    assert abs(plain - converged) > 1e-3                                   # the coarse mesh is wrong
    assert res.accuracy["certified"] is True and res.blade.mesh.elements > 2
    assert abs(res.lag_mode.damping_per_s - converged) < 1e-3
    assert _kinds(res)["spanwise"]["error_estimate_per_s"] <= 1e-3


def test_single_mode_blade_is_caught_and_refined():
    # hover, theta0 = 3 deg, flap-lag spring model: 1, 2, 3, 4 modes per motion give 0.14978,
    # 0.14944, 0.14877, 0.14871 1/s (N = 16, 5 x 2 stations; certificate.MODE_STEP)
    hover = OperatingPoint.from_degrees(mu=0.0, theta0_deg=3.0)
    blade = BladeSpec("flap-lag", n_modes=1, mesh=SpanwiseMesh(5, 2))
    res = stability_point(ROTOR, hover, blade, method=Collocation(intervals=16), tol=5e-4)
    assert res.accuracy["certified"] is True
    assert res.blade.n_modes >= 3
    assert res.lag_mode.damping_per_s == pytest.approx(0.14871, abs=5e-4)
    assert _kinds(res)["modes"]["error_estimate_per_s"] <= 5e-4


def test_unreachable_tolerance_is_flagged_not_hidden(capsys):
    res = stability_point(ROTOR, OP, method=Collocation(intervals=4, degree=1), tol=1e-12)
    assert res.accuracy["certified"] is False
    code = main(["stability", "--mu", "0.3", "--theta0", "3", "--alpha-s", "16", "--intervals", "4",
                 "--degree", "1", "--tol", "1e-12"])
    assert code == 4
    assert "NOT certified" in capsys.readouterr().err


def test_methods_own_their_refinement_description_and_counterpart():
    """The certificate and the robust ladder ask the method (no isinstance dispatch)."""
    from dataclasses import replace
    from casrotor.blade.defaults import default_collocation
    from casrotor.periodic.shooting import Shooting
    c = Collocation(intervals=12, degree=3, max_iter=7)
    assert c.refined() == replace(c, intervals=24)
    assert c.describe() == "collocation N=12 d=3 legendre"
    assert c.counterpart() == Shooting(max_iter=7)
    s = Shooting(max_iter=9)
    assert s.refined() == replace(s, segments=4, abstol=1e-14, reltol=1e-14)
    assert s.describe() == "shooting K=2 tol=1e-12"
    # the robust ladder's fallback: collocation on the theory's default mesh, same budget
    assert s.counterpart(default_collocation("quasisteady")) == default_collocation("quasisteady", max_iter=9)
    assert Collocation().jit is False


def test_solver_cache_is_keyed_by_the_problem_functions():
    """Built solvers are reused for the same problem Functions (other parameter values too) and
    never for a problem whose Functions died (casrotor.periodic.cache.SOLVERS, weak owners)."""
    import gc
    import casadi as ca
    import numpy as np
    from casrotor.periodic.problem import PeriodicProblem

    def oscillator():
        x, t = ca.SX.sym("x", 2), ca.SX.sym("t")
        rhs = ca.Function("osc", [x, t, ca.SX.sym("z", 0), ca.SX.sym("p", 0)],
                          [ca.vertcat(x[1], -0.1 * x[1] - x[0] + ca.cos(t))])
        return PeriodicProblem(rhs=rhs, period=2 * np.pi)

    method = Collocation(intervals=6, degree=2)
    prob = oscillator()
    first = method.solver(prob)
    assert method.solver(prob.with_parameters([])) is first
    del prob
    gc.collect()
    assert method.solver(oscillator()) is not first


def test_refinements_that_are_not_attempted_cannot_certify():
    """Beyond 20 stations with a stall theory, or 8 modes, the certificate does not refine; the
    discretisation then has no estimate and the result is not certified (never silently
    skipped)."""
    from types import SimpleNamespace

    from casrotor.blade.certificate import certify_point, refinements

    stalled = BladeSpec(aero="dynamic-stall", mesh=SpanwiseMesh(10, 2))
    assert refinements(Collocation(), stalled)["spanwise"] is None
    assert refinements(Collocation(), BladeSpec(aero="dynamic-stall"))["spanwise"] is not None
    assert refinements(Collocation(), BladeSpec("flap-lag", n_modes=8))["modes"] is None

    def solve(method, blade, guess):      # a stand-in result: the same damping at every mesh
        mode = SimpleNamespace(label="lag-1", damping_per_s=0.1)
        floquet = SimpleNamespace(modes=(mode,), mode=lambda label: mode)
        return SimpleNamespace(lag_mode=mode, floquet=floquet, orbit=None, blade=blade, accuracy={})

    from unittest import mock
    with mock.patch("casrotor.blade.certificate.replace",
                    lambda obj, **kw: SimpleNamespace(**(vars(obj) | kw))):
        res = certify_point(solve, Collocation(), stalled, tol=1e-3)
    kinds = {d["kind"]: d for d in res.accuracy["discretisations"]}
    assert kinds["time"]["error_estimate_per_s"] == 0.0
    assert kinds["spanwise"]["error_estimate_per_s"] == float("inf")
    assert res.accuracy["certified"] is False


def test_spanwise_refinement_doubles_elements_and_falls_back_to_one_more_gauss_point():
    """Doubling within the station limit; one more Gauss point where doubling would exceed it
    (the stall theories' 5 x 3 default would need 30 stations doubled, 20 with 5 x 4); none when
    both exceed it."""
    from casrotor.blade.certificate import spanwise_refinement

    assert spanwise_refinement(SpanwiseMesh(5, 2), 20) == SpanwiseMesh(10, 2)
    assert spanwise_refinement(SpanwiseMesh(5, 3), 20) == SpanwiseMesh(5, 4)
    assert spanwise_refinement(SpanwiseMesh(5, 4), 20) is None
    assert spanwise_refinement(SpanwiseMesh(5, 3), 100) == SpanwiseMesh(10, 3)

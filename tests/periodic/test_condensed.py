"""The condensed collocation (Collocation(condensed=True)) against the full transcription.

Both solve the same collocation equations to the same IPOPT tolerance (1e-10), the condensed
form with the interval states eliminated (casrotor.periodic.condensed). Their solutions differ
only by the solvers' final residuals (~1e-11 and below), so orbit, unknowns, Floquet
multipliers and lag damping agree far inside the issue's 1e-9 (measured: 1e-14 to 1e-12);
small meshes keep the run short (the equations, not the mesh, are what is compared).

The condensed Jacobian (implicit-function blocks) is compared with central differences of the
condensed equations themselves (each evaluation re-solves every interval to ~1e-13): with step
1e-6 the truncation error is ~1e-12 and the round-off ~1e-13 / 1e-6 = 1e-7, so 1e-6 relative
to the largest entry. Its Floquet factors are compared with the full transcription's formula
(Collocation.factor_data, an independent linear solve of the same blocks) to round-off, 1e-10.
"""

import numpy as np
import pytest

from casrotor.blade.model import SpanwiseMesh
from casrotor.blade.point import blade_model, periodic_problem
from casrotor.blade.spec import BladeSpec
from casrotor.blade.stability import stability_point
from casrotor.periodic.collocation import Collocation
from casrotor.periodic.condensed_solve import condensed_solver
from casrotor.rotor import load_rotor
from casrotor.rotor.operating import OperatingPoint

ROTOR = load_rotor()
OP = OperatingPoint.from_degrees(mu=0.3, alpha_s_deg=16.0, theta0_deg=3.0)
OP2 = OperatingPoint.from_degrees(mu=0.31, alpha_s_deg=16.0, theta0_deg=3.0)
SMALL = SpanwiseMesh(5, 1)


@pytest.mark.parametrize("structure, aero, intervals", [
    ("rigid-flap-lag", "linear", 12),
    ("rigid-flap-lag", "quasisteady", 16),
    ("flap-lag", "linear", 8),
    ("flap-lag", "quasisteady", 8),
    pytest.param("rigid-flap-lag", "dynamic-stall", 8, marks=pytest.mark.slow),
    pytest.param("flap-lag-torsion", "beddoes-leishman", 8, marks=pytest.mark.slow),
], ids=["rigid-linear", "rigid-quasisteady", "elastic-linear", "elastic-quasisteady", "rigid-onera",
        "elastic-beddoes-leishman"])
def test_condensed_equals_full(structure, aero, intervals):
    blade = BladeSpec(structure, aero, mesh=SMALL)
    full = Collocation(intervals=intervals, degree=4)
    cond = Collocation(intervals=intervals, degree=4, condensed=True)
    a = stability_point(ROTOR, OP, blade, method=full)
    b = stability_point(ROTOR, OP, blade, method=cond)
    assert b.orbit.stats["solver"] == "ipopt-condensed"
    assert abs(a.lag_mode.damping_per_s - b.lag_mode.damping_per_s) < 1e-9
    np.testing.assert_allclose(b.orbit.x_nodes, a.orbit.x_nodes, rtol=0, atol=1e-9)
    np.testing.assert_allclose(b.orbit.stats["collocation_states"], a.orbit.stats["collocation_states"], rtol=0, atol=1e-9)
    np.testing.assert_allclose(b.orbit.z, a.orbit.z, rtol=0, atol=1e-12)
    np.testing.assert_allclose(b.orbit.averages, a.orbit.averages, rtol=0, atol=1e-12)
    # multipliers at round-off (|m| ~ 1e-16: aerodynamic states that decay by more than
    # 1e-16 per revolution) are noise in either form, real or complex by chance (so they may
    # pair differently into modes); the physical ones are compared
    ma = np.sort_complex(np.array([m.multiplier for m in a.floquet.modes if abs(m.multiplier) > 1e-8]))
    mb = np.sort_complex(np.array([m.multiplier for m in b.floquet.modes if abs(m.multiplier) > 1e-8]))
    np.testing.assert_allclose(mb, ma, rtol=0, atol=1e-9)
    # a continuation step from the previous orbit (the sweep's warm start) agrees as well
    a2 = stability_point(ROTOR, OP2, blade, method=full, guess=a.orbit)
    b2 = stability_point(ROTOR, OP2, blade, method=cond, guess=b.orbit)
    assert abs(a2.lag_mode.damping_per_s - b2.lag_mode.damping_per_s) < 1e-9


def _system(structure="rigid-flap-lag", intervals=6, degree=3):
    prob = periodic_problem(blade_model(ROTOR, BladeSpec(structure, "linear", mesh=SMALL)), OP)
    method = Collocation(intervals=intervals, degree=degree, condensed=True)
    _, evaluator, _ = condensed_solver(method, prob)
    return prob, method, evaluator


def _start(prob, method, evaluator, scale=0.02):
    """A perturbed, non-solution point v (solved orbit + noise) with its interval start."""
    orbit = Collocation(intervals=method.intervals, degree=method.degree).solve(prob)
    sys_ = evaluator.system
    xc = orbit.stats["collocation_states"].reshape(sys_.N, sys_.d, sys_.nx)
    evaluator.start(xc)
    rng = np.random.default_rng(3)
    x = orbit.x_nodes[:-1] + scale * rng.standard_normal(orbit.x_nodes[:-1].shape)
    S = np.cumsum(np.ones((sys_.N, sys_.nh)), axis=0) * 1e-3 if sys_.nz else np.zeros((sys_.N, 0))
    return np.concatenate([x.reshape(-1), orbit.z + 1e-3, S.reshape(-1)])


@pytest.mark.parametrize("structure", ["rigid-flap-lag", "flap-lag"])
def test_condensed_jacobian_against_finite_differences(structure):
    prob, method, ev = _system(structure)
    v = _start(prob, method, ev)
    J = np.asarray(ev.jacobian(v, prob.p).full())
    eps = 1e-6
    fd = np.zeros_like(J)
    for j in range(len(v)):
        e = np.zeros_like(v)
        e[j] = eps
        fd[:, j] = (ev.equations(v + e, prob.p) - ev.equations(v - e, prob.p)) / (2 * eps)
    assert np.all(np.isfinite(fd))
    assert np.max(np.abs(J - fd)) < 1e-6 * np.max(np.abs(J))
    # no derivative outside the cyclic block pattern: the differences vanish off it
    J_sp = ev.jacobian(v, prob.p)
    off = np.ones(J.shape, bool)
    rows, cols = J_sp.sparsity().get_triplet()
    off[rows, cols] = False
    assert np.max(np.abs(fd[off]), initial=0.0) < 1e-6 * np.max(np.abs(J))


def test_condensed_floquet_factors():
    prob, method, ev = _system("flap-lag", intervals=5, degree=3)
    orbit = method.solve(prob)
    own = method.transition_factors(prob, orbit)[1]                  # from the condensed solve
    assert orbit.stats.get("factor_states") is orbit.stats["collocation_states"]
    ref, _, _ = method.factor_data(prob, orbit.stats["collocation_states"], orbit.z, orbit.p)
    for a, b in zip(own, ref):
        np.testing.assert_allclose(a, b, rtol=0, atol=1e-10 * max(1.0, np.max(np.abs(b))))
    # and Phi_k = dE_k/dx_k by central differences of the interval solve (x_k perturbed)
    sys_ = ev.system
    x, z, _ = sys_.layout.unpack(np.concatenate([orbit.x_nodes[:-1].reshape(-1), orbit.z,
                                                 np.zeros(sys_.layout.n_s)]))
    X0 = orbit.stats["collocation_states"].reshape(sys_.N, sys_.d, sys_.nx)
    eps, k = 1e-6, 2

    def end(xx):
        sol = sys_.solve_intervals(xx, z, prob.p, X0, 1e-10)
        return sys_.D[0] * xx[k] + np.einsum("j,ji->i", sys_.D[1:], sol.X[k])
    fd = np.zeros((sys_.nx, sys_.nx))
    for i in range(sys_.nx):
        e = np.zeros_like(x)
        e[k, i] = eps
        fd[:, i] = (end(x + e) - end(x - e)) / (2 * eps)
    assert np.max(np.abs(fd - own[k])) < 1e-6 * max(1.0, np.max(np.abs(own[k])))


def test_condensed_is_part_of_the_method_identity():
    # solvers are cached by the Collocation object: the two forms must never share one
    assert Collocation(condensed=True) != Collocation(condensed=False)
    assert hash(Collocation(condensed=True)) != hash(Collocation(condensed=False))


def test_trim_and_sensitivities_work_on_the_condensed_form():
    """Issue 16: trim (extra unknowns and constraints) and the exact sensitivities keep working
    on the condensed form. Moment trim frees theta0, theta1c, theta1s (unknowns z with three
    averaged constraints); the condensed solve must return the full transcription's controls and
    damping to the solver tolerance (1e-9, as above). The sensitivities are formed from the
    rebuilt full unknown vector by CollocationResidual, so they are the same linear solves on
    orbits that differ by ~1e-11: 1e-7 relative to the derivative (or 1e-9 absolute) leaves a
    margin of 100x over that difference amplified by the conditioning of the trimmed system."""
    from casrotor.design.sensitivity import sensitivity_point
    from casrotor.design.trim import Trim, trim_point
    full, cond = Collocation(intervals=16, degree=3), Collocation(intervals=16, degree=3, condensed=True)
    op = OperatingPoint.from_degrees(mu=0.3, theta0_deg=3.0, alpha_s_deg=16.0)
    trim = Trim.moment(ct=0.005)
    a = trim_point(ROTOR, op, trim, method=full)
    b = trim_point(ROTOR, op, trim, method=cond)
    assert b.orbit.stats["solver"] == "ipopt-condensed"
    assert abs(b.thrust_coefficient - 0.005) < 1e-10
    for name in trim.free:
        assert abs(b.controls[name] - a.controls[name]) < 1e-9
    assert abs(a.lag_mode.damping_per_s - b.lag_mode.damping_per_s) < 1e-9
    wrt = ("mu", "ct")       # theta0 is an unknown of the moment trim, ct its target
    sa = sensitivity_point(ROTOR, op, wrt, method=full, trim=trim)
    sb = sensitivity_point(ROTOR, op, wrt, method=cond, trim=trim)
    for name in wrt:
        da, db = sa.lag_mode.d_damping[name], sb.lag_mode.d_damping[name]
        assert abs(da - db) <= max(1e-7 * abs(da), 1e-9), (name, da, db)
        np.testing.assert_allclose(sb.d_unknowns[name], sa.d_unknowns[name], rtol=1e-7, atol=1e-9)


def test_default_form_is_chosen_per_problem():
    """Collocation(condensed=None), the default, uses the condensed form where the point
    Jacobian is cheap against n_x^3 (CONDENSED_MAX_COST, thresholds inside the measured
    brackets): with jit the rigid blade with ONERA states (39 states, 0.29 instructions per
    n_x^3) yes, the linear rigid blade (137) no; without jit neither (never by default); an explicit
    True/False always wins. No compile is needed to decide (the SX pair's count)."""
    from casrotor.periodic.collocation import CONDENSED_MAX_COST
    from casrotor.periodic.points import point_functions
    linear = periodic_problem(blade_model(ROTOR, BladeSpec("rigid-flap-lag", "linear", mesh=SMALL)), OP)
    stall = periodic_problem(blade_model(ROTOR, BladeSpec("rigid-flap-lag", "dynamic-stall", mesh=SMALL)), OP)
    assert Collocation().condensed is None
    assert Collocation(jit=True).uses_condensed(stall) and not Collocation(jit=True).uses_condensed(linear)
    assert not Collocation().uses_condensed(stall) and not Collocation().uses_condensed(linear)
    assert Collocation(condensed=True).uses_condensed(linear)
    assert not Collocation(jit=True, condensed=False).uses_condensed(stall)
    # the measured brackets the thresholds sit in (docs/performance.md)
    cost = {name: point_functions(p, False)[1].n_instructions() / p.n_x ** 3
            for name, p in (("linear", linear), ("stall", stall))}
    assert cost["stall"] < CONDENSED_MAX_COST["jit"] < cost["linear"]
    assert CONDENSED_MAX_COST["vm"] is None     # never without jit (failing cold solves cost 3x)
    # outside the measured state counts the full transcription stays, however cheap the rhs:
    # a 2-state oscillator with jit
    import casadi as ca
    from casrotor.periodic.problem import PeriodicProblem
    x, t, z, p = ca.SX.sym("x", 2), ca.SX.sym("t"), ca.SX.sym("z", 0), ca.SX.sym("p", 0)
    osc = PeriodicProblem(rhs=ca.Function("osc", [x, t, z, p], [ca.vertcat(x[1], -x[0] - 0.1 * x[1] + ca.cos(t))]),
                          period=2 * np.pi, p=np.zeros(0))
    assert point_functions(osc, False)[1].n_instructions() / 8 < CONDENSED_MAX_COST["jit"]
    assert not Collocation(jit=True).uses_condensed(osc)

"""Verification of the rotor-level Floquet analysis (issue 18) on the rigid flap-lag blade with
linear aerodynamics: frozen inflow reproduces the single blade, the hover multiblade system is
time-invariant, one passage equals the revolution, a dissimilar blade breaks the symmetry."""

import math

import casadi as ca
import numpy as np
import pytest

from casrotor.blade.point import blade_model, periodic_problem
from casrotor.blade.spec import BladeSpec
from casrotor.floquet.analysis import product
from casrotor.periodic.collocation import Collocation
from casrotor.rotor import load_rotor
from casrotor.rotor.operating import OperatingPoint
from casrotor.rotorsystem.passage import passage_exponents
from casrotor.rotorsystem.problem import rotor_problem
from casrotor.rotorsystem.stability import rotor_stability_point

ROTOR = load_rotor()
SPEC = BladeSpec()
HOVER = OperatingPoint.from_degrees(mu=0.0, theta0_deg=5.0, coupling=1.0)
FORWARD = OperatingPoint.from_degrees(mu=0.3, alpha_s_deg=4.0, theta0_deg=5.0, coupling=1.0)
# 42 intervals per revolution: divisible by 3, so the one-passage mesh (14 intervals) is the
# first third of the revolution's mesh and both routes discretise alike.
METHOD = Collocation(intervals=42)
TWO_PI = 2 * np.pi


def _blade_orbit(op):
    return METHOD.solve(periodic_problem(blade_model(ROTOR, SPEC), op))


def _multipliers(res):
    return np.linalg.eigvals(res.floquet.monodromy)


@pytest.mark.parametrize("op", [HOVER, pytest.param(FORWARD, marks=pytest.mark.slow)], ids=["hover", "mu0.3"])
def test_frozen_inflow_rotor_contains_each_blade_exponent_once_per_blade(op):
    blade_orbit = _blade_orbit(op)
    model = blade_model(ROTOR, SPEC)
    times, factors = METHOD.transition_factors(periodic_problem(model, op), blade_orbit)
    blade_mult = np.linalg.eigvals(product(factors))
    res = rotor_stability_point(ROTOR, op, SPEC, inflow="uniform", frame="blade", method=METHOD,
                                blade_orbit=blade_orbit)
    rotor_mult = _multipliers(res)
    assert len(rotor_mult) == 3 * len(blade_mult)
    # frozen uniform inflow decouples the blades: the rotor's factors are three copies of the
    # blade's on the same mesh, so the multipliers agree to round-off (1e-8 per the issue; a
    # threefold eigenvalue of a block-diagonal matrix is not defective, so it stays accurate)
    for mu_b in blade_mult:
        assert np.sum(np.abs(rotor_mult - mu_b) < 1e-8) == 3, (mu_b, rotor_mult)
    # the uniform inflow is the single blade's momentum inflow
    assert res.orbit.z[0] == pytest.approx(blade_orbit.z[0], abs=1e-12)


def test_hover_multiblade_system_is_time_invariant_and_its_eigenvalues_are_the_exponents():
    res = rotor_stability_point(ROTOR, HOVER, SPEC, inflow="dynamic", frame="multiblade", method=METHOD)
    model, orbit = res.model, res.orbit
    assert model.frame == "multiblade" and model.period == pytest.approx(TWO_PI / 3)
    # the fixed-frame orbit is an equilibrium (the IPOPT tolerance is 1e-10)
    assert np.ptp(orbit.x_dense, axis=0).max() < 1e-9
    X, psi = ca.SX.sym("X", model.n_x), ca.SX.sym("psi")
    J = ca.Function("J", [X, psi], [ca.jacobian(model.rhs(X, psi, orbit.z, orbit.p), X)])
    A0 = np.asarray(J(orbit.x_nodes[0], 0.0))
    # and its Jacobian does not depend on the azimuth (round-off)
    assert np.abs(np.asarray(J(orbit.x_nodes[0], 0.9)) - A0).max() < 1e-10 * np.abs(A0).max()
    eigs = np.linalg.eigvals(A0)
    omega = ROTOR.rotor_speed_rad_s
    for mode in res.modes:
        eta = -mode.damping_per_s / omega + 1j * mode.fixed_frequency_per_rev
        assert np.abs(eigs - eta).min() < 1e-8, (mode.name, eta, eigs)
    assert len(res.modes) == 8  # 3 x 2 structural pairs, inflow: one real, one pair


def test_one_passage_analysis_equals_the_revolution():
    passage = rotor_stability_point(ROTOR, FORWARD, SPEC, inflow="dynamic", frame="multiblade", method=METHOD)
    full = rotor_stability_point(ROTOR, FORWARD, SPEC, inflow="dynamic", frame="blade", method=METHOD)
    assert passage.model.period == pytest.approx(TWO_PI / 3) and full.model.period == pytest.approx(TWO_PI)
    # Lambda_revolution = Lambda_passage^3; both are discretisations of the same Floquet
    # problem on the same mesh density, in different coordinates, so they agree to the
    # collocation error of linear aerodynamics at N = 42 (~1e-10, docs/validation.md)
    mp = _multipliers(passage) ** 3
    mf = _multipliers(full)
    for m in mf:
        assert np.abs(mp - m).min() < 1e-8, (m, mp)
    # the blade-permutation passage operator of the revolution's own factors: exact algebra
    problem = rotor_problem(full.model, FORWARD)
    times, factors = full.orbit.method.transition_factors(problem, full.orbit)
    eta = passage_exponents(full.model, times, factors)
    mg = np.exp(eta * TWO_PI)
    for m in mf:
        assert np.abs(mg - m).min() < 1e-10 * max(1.0, abs(m)), (m, mg)
    # the same rotor-level lag damping by both routes [1/s]
    lag_p = passage.mode("lag-1 regressing").damping_per_s
    lag_f = sorted(m.damping_per_s for m in full.modes if m.name.startswith("lag"))
    assert np.abs(np.array(lag_f) - lag_p).min() < 1e-8


def test_dissimilar_blade_breaks_the_symmetry_and_the_revolution_route_solves_it():
    offsets = {0: {"theta0": math.radians(1.0)}}   # a 1 deg pitch mistrack on blade 0
    res = rotor_stability_point(ROTOR, HOVER, SPEC, inflow="dynamic", offsets=offsets, method=METHOD)
    assert res.model.frame == "blade" and res.model.period == pytest.approx(TWO_PI)
    assert not res.model.identical
    assert res.orbit.periodicity_residual < 1e-9
    # the mistracked blade flaps higher: its mean coning exceeds the others' (beta of blade m is
    # state m); blades 1 and 2 differ too (one leads blade 0, one trails it through the
    # inflow pattern that turns with the rotor)
    x = res.orbit.x_dense
    assert x[:, 0].mean() > max(x[:, 1].mean(), x[:, 2].mean()) + 1e-3
    # the hover orbit is no longer an equilibrium in the fixed frame: the inflow states vary
    # with the rotor (lambda_c, lambda_s carry the 1/rev of the heavier-loaded blade)
    assert np.ptp(x[:, -2]) > 1e-5
    symmetric = rotor_stability_point(ROTOR, HOVER, SPEC, inflow="dynamic", frame="blade", method=METHOD)
    lag = lambda r: np.sort([m.damping_per_s for m in r.modes if m.name.startswith("lag")])  # noqa: E731
    assert np.abs(lag(res) - lag(symmetric)).max() > 1e-5


@pytest.mark.slow
def test_collocation_and_shooting_agree_on_the_rotor_lag_damping():
    from casrotor.periodic.shooting import Shooting
    blade_orbit = _blade_orbit(FORWARD)
    col = rotor_stability_point(ROTOR, FORWARD, SPEC, inflow="dynamic", frame="multiblade", method=METHOD,
                                blade_orbit=blade_orbit)
    sho = rotor_stability_point(ROTOR, FORWARD, SPEC, inflow="dynamic", method=Shooting(), blade_orbit=blade_orbit)
    # the bound, 1e-4 1/s (both methods are ~1e-9 accurate on this smooth problem)
    for name in ("lag-1 regressing", "lag-1 collective", "lag-1 progressing"):
        assert abs(col.mode(name).damping_per_s - sho.mode(name).damping_per_s) < 1e-4, name


@pytest.mark.slow
@pytest.mark.parametrize("op", [HOVER, FORWARD], ids=["hover", "mu0.3"])
def test_frozen_inflow_elastic_rotor_contains_each_blade_exponent_once_per_blade(op):
    spec = BladeSpec(structure="flap-lag-torsion")
    model = blade_model(ROTOR, spec)
    problem = periodic_problem(model, op)
    blade_orbit = METHOD.solve(problem)
    times, factors = METHOD.transition_factors(problem, blade_orbit)
    blade_mult = np.linalg.eigvals(product(factors))
    res = rotor_stability_point(ROTOR, op, spec, inflow="uniform", frame="blade", method=METHOD,
                                blade_orbit=blade_orbit)
    rotor_mult = _multipliers(res)
    # same mesh, decoupled identical blocks: round-off (see the rigid case); the threshold is
    # relative to the multiplier for the strongly damped torsion modes' tiny multipliers
    for mu_b in blade_mult:
        assert np.sum(np.abs(rotor_mult - mu_b) < 1e-8 * max(1.0, abs(mu_b))) == 3, (mu_b, rotor_mult)


def test_twisted_passage_in_blade_coordinates_equals_the_multiblade_passage():
    """One passage in blade coordinates with x(Delta) = P x(0) (block-sparse equations) gives
    the multiblade route's rotor modes: same mesh, same Floquet problem, different coordinates
    (collocation error of linear aerodynamics, ~1e-10, against the 1e-8 bound)."""
    mb = rotor_stability_point(ROTOR, FORWARD, SPEC, inflow="dynamic", frame="multiblade", method=METHOD)
    tw = rotor_stability_point(ROTOR, FORWARD, SPEC, inflow="dynamic", frame="twisted", method=METHOD)
    assert tw.model.frame == "blade" and tw.orbit.period == pytest.approx(TWO_PI / 3)
    mm, mt = _multipliers(mb), _multipliers(tw)
    for m in mm:
        assert np.abs(mt - m).min() < 1e-8, (m, mt)
    for a, b in zip(mb.modes, tw.modes):
        assert a.name == b.name
        assert abs(a.damping_per_s - b.damping_per_s) < 1e-8
        assert abs(a.fixed_frequency_per_rev - b.fixed_frequency_per_rev) < 1e-8


def test_default_route_is_the_twisted_passage_where_it_applies():
    from casrotor.periodic.shooting import Shooting
    from casrotor.rotorsystem.stability import default_route
    assert default_route(3, "dynamic", Collocation()) == "twisted"
    assert default_route(5, "dynamic", Collocation()) == "twisted"
    assert default_route(4, "dynamic", Collocation()) == "multiblade"    # even N: two passages
    assert default_route(3, "uniform", Collocation()) == "multiblade"    # the unknown mean inflow
    assert default_route(3, "dynamic", Shooting()) == "multiblade"
    assert default_route(3, "dynamic", Collocation(), {0: {"theta0": 0.01}}) == "blade"

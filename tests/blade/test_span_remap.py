"""A solved orbit carried to another spanwise quadrature (casrotor.blade.span_remap)."""

import numpy as np
import pytest

from casrotor.blade.span_remap import interpolation_weights, station_map

OLD_RADII = np.array([0.2, 0.4, 0.6, 0.8])
NEW_RADII = np.array([0.15, 0.3, 0.5, 0.7, 0.9])


def _names(structural, per_station, n_stations):
    return tuple(structural) + tuple(f"{s}@{j}" for j in range(n_stations) for s in per_station)


def test_weights_interpolate_linear_functions_exactly_inside_and_hold_the_ends_outside():
    f = lambda r: 3.0 - 2.0 * r  # noqa: E731
    for r in (0.2, 0.33, 0.5, 0.79, 0.8):
        assert interpolation_weights(OLD_RADII, r) @ f(OLD_RADII) == pytest.approx(f(r), abs=1e-14)
    assert interpolation_weights(OLD_RADII, 0.1) @ f(OLD_RADII) == f(0.2)
    assert interpolation_weights(OLD_RADII, 0.95) @ f(OLD_RADII) == f(0.8)


def test_structural_states_are_copied_and_stall_states_interpolated_by_radius():
    old = _names(("beta", "zeta", "dbeta", "dzeta"), ("a", "b"), len(OLD_RADII))
    new = _names(("beta", "zeta", "dbeta", "dzeta"), ("a", "b"), len(NEW_RADII))
    apply = station_map(old, OLD_RADII, new, NEW_RADII)
    times = np.linspace(0.0, 1.0, 7)[:, None]
    # state a = radius * (1 + t), b = -radius: linear in r, so exact inside the old stations
    x_old = np.hstack([np.full((7, 4), [1.0, 2.0, 3.0, 4.0])]
                      + [np.hstack([r * (1 + times), np.full((7, 1), -r)]) for r in OLD_RADII])
    x_new = apply(x_old)
    assert x_new.shape == (7, len(new))
    np.testing.assert_array_equal(x_new[:, :4], x_old[:, :4])
    clipped = np.clip(NEW_RADII, OLD_RADII[0], OLD_RADII[-1])
    for j, r in enumerate(clipped):
        np.testing.assert_allclose(x_new[:, 4 + 2 * j], r * (1 + times[:, 0]), atol=1e-14)
        np.testing.assert_allclose(x_new[:, 5 + 2 * j], -r, atol=1e-14)


def test_states_that_differ_other_than_by_station_are_not_carried_over():
    old = _names(("beta", "zeta", "dbeta", "dzeta"), ("a",), len(OLD_RADII))
    assert station_map(old, OLD_RADII, _names(("w1", "v1", "dw1", "dv1"), ("a",), 5), NEW_RADII) is None
    assert station_map(old, OLD_RADII, _names(("beta", "zeta", "dbeta", "dzeta"), ("c",), 5), NEW_RADII) is None


def test_added_modes_start_at_rest_and_fewer_modes_are_not_carried_over():
    old = ("flap1", "lag1", "dflap1", "dlag1")
    new = ("flap1", "flap2", "lag1", "lag2", "dflap1", "dflap2", "dlag1", "dlag2")
    apply = station_map(old, np.array([]), new, np.array([]))
    np.testing.assert_array_equal(apply(np.array([[1.0, 2.0, 3.0, 4.0]])), [[1.0, 0.0, 2.0, 0.0, 3.0, 0.0, 4.0, 0.0]])
    assert station_map(new, np.array([]), old, np.array([])) is None


@pytest.mark.slow
def test_refined_stall_mesh_from_a_coarse_orbit_converges_to_the_same_damping_in_fewer_iterations():
    # measured (rigid, ONERA, mu 0.3): 7 IPOPT iterations cold, 2 warm, damping equal to 2e-13
    from casrotor.blade.model import SpanwiseMesh
    from casrotor.blade.spec import BladeSpec
    from casrotor.blade.stability import stability_point
    from casrotor.rotor import load_rotor
    from casrotor.rotor.operating import OperatingPoint
    rotor = load_rotor()
    op = OperatingPoint(mu=0.3, alpha_s=np.radians(16), theta0=np.radians(3))
    base = stability_point(rotor, op, BladeSpec(aero="dynamic-stall", mesh=SpanwiseMesh(5, 2)))
    fine = BladeSpec(aero="dynamic-stall", mesh=SpanwiseMesh(5, 3))
    cold = stability_point(rotor, op, fine)
    warm = stability_point(rotor, op, fine, guess=base.orbit)
    # both are IPOPT solutions of the same equations at tol 1e-10: the damping agrees far below
    # the certificate's 1e-3 and above round-off
    assert abs(warm.lag_mode.damping_per_s - cold.lag_mode.damping_per_s) < 1e-8
    assert warm.orbit.stats["iterations"] < cold.orbit.stats["iterations"]

"""The multiblade transformation and the Pitt-Peters inflow model on their own (no blade)."""

import casadi as ca
import numpy as np
import pytest

from casrotor.aero.inflow import inflow_residual
from casrotor.rotorsystem.multiblade import coordinate_names, transformation
from casrotor.rotorsystem.pitt_peters import apparent_mass, flow_parameters, inflow_rate, steady_inflow


@pytest.mark.parametrize("n_blades", [3, 4, 5, 6])
def test_transformation_is_inverse_and_shift_covariant(n_blades):
    psi = 0.37
    T, dT, Tinv = transformation(psi, n_blades)
    assert len(coordinate_names(n_blades)) == n_blades
    # round-off only (entries are sines and cosines, N <= 6)
    assert np.abs(Tinv @ T - np.eye(n_blades)).max() < 1e-14
    # shifting psi by one passage shifts the blade index: T(psi + Delta) = P T(psi) except the
    # differential column (-1)^m, which changes sign (even N)
    P = np.roll(np.eye(n_blades), 1, axis=1)  # (P q)_m = q_{m+1}
    T2, _, _ = transformation(psi + 2 * np.pi / n_blades, n_blades)
    sign = np.array([-1.0 if c == "d" else 1.0 for c in coordinate_names(n_blades)])
    assert np.abs(T2 - P @ T * sign[None, :]).max() < 1e-14
    # dT is the derivative (central difference, h = 1e-6: truncation 1e-12, round-off 1e-10)
    h = 1e-6
    fd = (transformation(psi + h, n_blades)[0] - transformation(psi - h, n_blades)[0]) / (2 * h)
    assert np.abs(fd - dT).max() < 1e-8


@pytest.mark.parametrize("mu, alpha_s", [(0.0, 0.0), (0.2, 0.05), (0.35, -0.1)])
def test_steady_uniform_inflow_is_momentum_inflow(mu, alpha_s):
    ct = 0.005
    lam = steady_inflow([ct, 0.0, 0.0], mu, alpha_s)
    # the momentum residual is 2 lambda_i v_T - C_T: zero to round-off at the fixed point
    assert abs(float(inflow_residual(lam[0], ct, mu, alpha_s))) < 1e-12
    # a uniform loading induces the Coleman/Mangler-Squire fore-aft gradient and no lateral one:
    # lambda_c = (15 pi/64) X C_T / v_T, with X = tan(chi/2)
    _, v_t, _, X = flow_parameters(lam[0], mu, alpha_s)
    assert lam[1] == pytest.approx(15 * np.pi / 64 * X * ct / v_t, rel=1e-10, abs=1e-14)
    assert lam[2] == 0.0


def test_inflow_time_constants_are_the_apparent_masses_over_the_mass_flow():
    """In hover, at fixed loads, the linearised inflow has eigenvalues -2 v_m / M_00 (uniform)
    and -v_m / (2 M_11) (first harmonics, twice): Pitt and Peters' time constants."""
    ct = 0.004
    lam0 = steady_inflow([ct, 0.0, 0.0], 0.0, 0.0)
    lam, loads = ca.SX.sym("lam", 3), ca.DM([ct, 0.0, 0.0])
    J = ca.Function("J", [lam], [ca.jacobian(inflow_rate(lam, loads, 0.0, 0.0), lam)])
    eig = np.sort(np.linalg.eigvals(np.asarray(J(lam0))).real)
    _, _, v_m, _ = flow_parameters(lam0[0], 0.0, 0.0)
    M = np.diag(apparent_mass())
    expected = np.sort([-2 * v_m / M[0], -v_m / (2 * M[1]), -v_m / (2 * M[2])])
    # closed form against CasADi's exact derivative: round-off only
    assert np.abs(eig - expected).max() < 1e-10 * np.abs(expected).max()
    # hover mass flow is twice the inflow (momentum: d C_T / d lambda = 4 lambda), up to the
    # regularisation: relative (LAMBDA_EPS / lambda)^4 / 4 ~ 6e-8 here
    assert v_m == pytest.approx(2 * lam0[0], rel=1e-6)


@pytest.mark.parametrize("mu", [0.0, 0.1, 0.3, 0.5])
def test_inflow_alone_is_stable_at_every_skew(mu):
    """At fixed loads the three inflow states decay (positive apparent masses, det Lt > 0):
    the eigenvalues of the linearised inflow all have negative real parts."""
    ct = 0.004
    lam0 = steady_inflow([ct, 0.0, 0.0], mu, 0.0)
    lam = ca.SX.sym("lam", 3)
    J = ca.Function("J", [lam], [ca.jacobian(inflow_rate(lam, ca.DM([ct, 0.0, 0.0]), mu, 0.0), lam)])
    assert np.linalg.eigvals(np.asarray(J(lam0))).real.max() < 0.0


@pytest.mark.parametrize("mu, alpha_s_deg", [(0.1, 16.0), (0.3, 16.0), (0.55, 16.0), (0.3, 4.0)])
def test_inflow_is_symmetric_under_reflection_in_the_disk_plane(mu, alpha_s_deg):
    """Reflection in the disk plane maps flow up through the disk with loads C onto flow down
    through it with loads -C (lambda -> -lambda, alpha_s -> -alpha_s, in-plane flow unchanged);
    the linear actuator disk must give the reflected inflow and rates. At the seed's 16 deg aft
    tilt and low thrust the flow comes up through the disk (lambda_0 < 0), which is the case
    where a skew angle atan(mu / lambda_0) > 90 deg broke this symmetry."""
    alpha = np.radians(alpha_s_deg)
    loads = np.array([0.002, 0.0003, -0.0002])
    up = steady_inflow(loads, mu, alpha)
    down = steady_inflow(-loads, mu, -alpha)
    if alpha_s_deg == 16.0:
        assert up[0] < 0.0  # the case of interest: flow up through the disk
    # fixed points of the same contraction to round-off (200 averaged iterations)
    assert np.abs(up + down).max() < 1e-12
    lam = up + np.array([0.003, -0.002, 0.001])   # off the fixed point: the full rate
    r_up = np.asarray(inflow_rate(ca.DM(lam), ca.DM(loads), mu, alpha)).ravel()
    r_down = np.asarray(inflow_rate(ca.DM(-lam), ca.DM(-loads), mu, -alpha)).ravel()
    assert np.abs(r_up + r_down).max() < 1e-12 * max(1.0, np.abs(r_up).max())


@pytest.mark.parametrize("mu", [0.1, 0.3, 0.55])
def test_inflow_alone_is_stable_with_the_flow_up_through_the_disk(mu):
    """The seed's 16 deg aft tilt at low thrust: lambda_0 < 0, the wake above the disk; at fixed
    loads the inflow still decays (with atan(mu / lambda_0) > 90 deg, 2 (1 - X^2) < 0)."""
    alpha, ct = np.radians(16.0), 0.001
    lam0 = steady_inflow([ct, 0.0, 0.0], mu, alpha)
    assert lam0[0] < 0.0
    lam = ca.SX.sym("lam", 3)
    J = ca.Function("J", [lam], [ca.jacobian(inflow_rate(lam, ca.DM([ct, 0.0, 0.0]), mu, alpha), lam)])
    assert np.linalg.eigvals(np.asarray(J(lam0))).real.max() < 0.0
    _, _, _, X = flow_parameters(lam0[0], mu, alpha)
    assert X < 1.0   # the skew angle that enters the gains is at most 90 deg

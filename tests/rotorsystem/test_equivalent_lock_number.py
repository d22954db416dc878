"""The low-frequency limit of dynamic inflow in hover against the closed-form equivalent Lock
number (docs/theory/dynamic_inflow.md, "Low-frequency limit").

The quasi-static limit of the inflow (apparent mass -> 0) is the Schur complement of the
inflow block of the hover multiblade Jacobian (the rotor is time-invariant there). Strip theory
of a rigid flapping blade (hinge offset e, aerodynamic span [x_0, 1], linear lift, uniform
hover inflow lambda, mass-flow parameter v_m = 2 lambda) gives the ratio of the flap damping
with quasi-static inflow to that with frozen inflow:

    cyclic:      1 - (I_b^2 / I_a) s / (1 + s I_c),      s   = sigma a / (2 v_m)
    collective:  1 - (J_b^2 / I_a) s0 / (1 + s0 J_c),    s0  = sigma a / (4 v_m)

with I_a = int r (r-e)^2, I_b = int r^2 (r-e), I_c = int r^3, J_b = int r (r-e), J_c = int r
over [x_0, 1]. For e = x_0 = 0 the cyclic ratio is 1/(1 + sigma a/(16 lambda)), the
equivalent Lock number gamma*/gamma of Peters and Gaonkar (Gaonkar and Peters 1986 review),
and the collective one 1 - (8/9) q/(1 + q), q = sigma a/(16 lambda).
"""

import casadi as ca
import numpy as np
import pytest

from casrotor.blade.spec import BladeSpec
from casrotor.periodic.collocation import Collocation
from casrotor.rotor import load_rotor
from casrotor.rotor.operating import OperatingPoint
from casrotor.rotorsystem.pitt_peters import flow_parameters
from casrotor.rotorsystem.stability import rotor_stability_point

ROTOR = load_rotor()


def _closed_form(rotor, structure, v_m):
    sigma_a = rotor.geometry.solidity * rotor.airfoil.lift_curve_slope_per_rad
    e = rotor.geometry.hinge_offset
    x0, _ = structure.aero_span()
    # exact polynomial integrals by Gauss-Legendre (degree <= 3: 3 points suffice)
    g, w = np.polynomial.legendre.leggauss(3)
    r = x0 + 0.5 * (1 - x0) * (g + 1)
    w = 0.5 * (1 - x0) * w
    I_a, I_b, I_c = (np.sum(w * f) for f in (r * (r - e) ** 2, r ** 2 * (r - e), r ** 3))
    J_b, J_c = np.sum(w * r * (r - e)), np.sum(w * r)
    s, s0 = sigma_a / (2 * v_m), sigma_a / (4 * v_m)
    return 1 - I_b ** 2 / I_a * s / (1 + s * I_c), 1 - J_b ** 2 / I_a * s0 / (1 + s0 * J_c)


# 8 deg in the default run (the docs' table); 5 deg, the same closed form at another thrust
# (and inflow, so another mass flow v_m), in the slow run: it adds ~4-9 s on a loaded machine
@pytest.mark.parametrize("theta0_deg", [pytest.param(5.0, marks=pytest.mark.slow), 8.0])
def test_quasi_static_inflow_flap_damping_matches_the_equivalent_lock_number(theta0_deg):
    op = OperatingPoint.from_degrees(mu=0.0, theta0_deg=theta0_deg, coupling=0.0)
    res = rotor_stability_point(ROTOR, op, BladeSpec(), inflow="dynamic", frame="multiblade",
                                method=Collocation(intervals=42))
    model, orbit = res.model, res.orbit
    X = ca.SX.sym("X", model.n_x)
    A = np.asarray(ca.Function("J", [X], [ca.jacobian(model.rhs(X, 0.0, orbit.z, orbit.p), X)])(orbit.x_nodes[0]))
    ns = model.n_x - 3
    frozen = A[:ns, :ns]
    quasi = frozen - A[:ns, ns:] @ np.linalg.solve(A[ns:, ns:], A[ns:, :ns])
    _, _, v_m, _ = flow_parameters(orbit.x_nodes[0][-3], 0.0, 0.0)
    cyclic, collective = _closed_form(ROTOR, model.blade.structure, v_m)

    def flap_damping(M, coordinate):
        """Real part of the eigenvalue whose eigenvector is mostly flap of ``coordinate``
        (0: collective, 1: cyclic cosine, 2: sine; flap displacement of coordinate j is state j)."""
        lam, vec = np.linalg.eig(M)
        flap = np.abs(vec[[0, 1, 2], :]) ** 2
        score = flap[coordinate] if coordinate == 0 else flap[1] + flap[2]
        return lam[np.argsort(-score)[:2 if coordinate == 0 else 4]].real

    # frozen inflow: all flap multiblade modes share the blade's flap damping
    ref = flap_damping(frozen, 0)[0]
    ratio_col = flap_damping(quasi, 0)[0] / ref
    ratio_cyc = flap_damping(quasi, 1) / ref
    # Tolerance 2%: the closed form is strip theory of a flap-only blade; the model also has
    # the lag degree of freedom with its Coriolis coupling, the refined linear theory's drag
    # terms and the exact kinematics, measured to shift the ratios by 0.5-1% at these points.
    assert ratio_col == pytest.approx(collective, rel=0.02)
    assert np.allclose(ratio_cyc, cyclic, rtol=0.02)
    # and the inflow matters here: the cyclic flap damping drops by more than a quarter
    assert cyclic < 0.75

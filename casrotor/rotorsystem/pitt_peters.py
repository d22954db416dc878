"""Pitt-Peters dynamic inflow: three states of the induced inflow over the disk,

    lambda(x, psi) = lambda_0 + x (lambda_c cos psi + lambda_s sin psi)        (x = r/R),

driven by the rotor's aerodynamic thrust and first-harmonic thrust moments (Pitt and Peters
1981; Peters and HaQuang 1988; Gaonkar and Peters 1986 review; docs/theory/dynamic_inflow.md):

    M d/dpsi [lambda_i, lambda_c, lambda_s] + V Lt^-1 [lambda_i, lambda_c, lambda_s] = [C_T, C_c, C_s]

in time psi = Omega t, with lambda_i = lambda_0 + mu tan(alpha_s) the induced part of the total
uniform inflow lambda_0 (the state here, the same quantity as the blade model's inflow ratio),
C_T the thrust coefficient and C_c, C_s = (1/(rho pi R^2 (Omega R)^2 R)) times the moments
integral x f_z [cos psi, sin psi] over the disk, i.e. the projections of the loading on the
inflow shapes (positive where the disk carries more lift towards psi = 0, the tail, resp.
psi = pi/2, the advancing side). This sign choice makes both M and Lt positive; Peters' roll
and pitch moments C_L, C_M differ from C_s, C_c by signs only.

    M  = diag(8/(3 pi), 16/(45 pi), 16/(45 pi))     apparent masses of the impermeable disk
                                                     (Pitt and Peters 1981; Peters-HaQuang
                                                     give 128/(75 pi) as an option for M_00)
    Lt = [[1/2,         -15 pi X/64,  0          ],      ordering (0, c, s); Peters and
          [15 pi X/64,  2 (1 - X^2),  0          ],      HaQuang's 4 cos chi/(1 + cos chi)
          [0,           0,            2 (1 + X^2)]]      and 4/(1 + cos chi) in terms of X
    X  = tan(chi/2), chi = atan(mu / |lambda_0|) the wake skew angle (below: flow up through the disk)
    V  = diag(v_T, v_m, v_m), v_T = sqrt(mu^2 + lambda_0^2), v_m = (mu^2 + lambda_0 (lambda_0 +
         lambda_i)) / v_T (the mass-flow parameter; Peters and HaQuang 1988).

The skew coupling is not symmetric: a uniform loading raises the inflow over the rear of the
disk (lambda_c = +(15 pi X/64) C_T / v_T, Coleman's and Mangler-Squire's fore-aft gradient),
and a rear-heavy loading lowers the mean (-15 pi X/64). With equal signs Lt would be indefinite
at high skew ((1 - X^2) < (15 pi X/64)^2 for chi above about 70 deg) and the inflow unstable on
its own; with opposite signs det Lt = (1 - X^2) + (15 pi X/64)^2 > 0 at every skew angle.

Flow up through the disk (the seed's 16 deg aft shaft tilt at low thrust: lambda_0 < 0). The
wake then leaves above the disk, and atan(mu / lambda_0) exceeds 90 deg, where Pitt and Peters'
gains are not defined (X > 1 makes 2 (1 - X^2) negative and Lt indefinite as chi -> 180 deg, an
axial windmill with an infinite fore-aft gradient). The linear actuator-disk problem is symmetric
under reflection in the disk plane: it maps the flow up through the disk with thrust C onto the
flow down through it with thrust -C, and the induced velocity w onto -w, while the in-plane
flow, azimuth and load moments are unchanged. Linearity in the loads then gives the gains of
the reflected problem, whose skew is 180 deg - chi: the skew angle that enters Lt is measured
from the side the wake leaves on, chi = atan(mu / |lambda_0|) <= 90 deg, X = mu / (v_T +
|lambda_0|). V and the momentum row are already reflection-invariant (v_T, and lambda_0
(lambda_0 + lambda_i), are even in (lambda_0, lambda_i)). This is an extension by symmetry,
not a result of Pitt and Peters' paper, and the actuator disk itself is a weak model near the
windmill brake state.

Steady part: with C_c = 0 in hover (X = 0) the first row is 2 v_T lambda_i = C_T, today's
momentum inflow (casrotor.aero.inflow, same regularisation LAMBDA_EPS in v_T). Linearised,
d(v_T lambda_i)/d lambda_0 = v_m, so the perturbation gains are those of Peters' perturbation
form, plus the terms from dV/d lambda_0 and dX/d lambda_0 times the steady cyclic inflow
(zero in hover), which the nonlinear form keeps.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from casrotor.aero.inflow import LAMBDA_EPS

# Apparent masses (Pitt and Peters 1981): uniform 8/(3 pi), first moments 16/(45 pi).
APPARENT_MASS = {"pitt-peters": (8.0 / (3.0 * np.pi), 16.0 / (45.0 * np.pi), 16.0 / (45.0 * np.pi)),
                 "peters-haquang": (128.0 / (75.0 * np.pi), 16.0 / (45.0 * np.pi), 16.0 / (45.0 * np.pi))}
# Mangler-Squire / Coleman skew coupling coefficient of the L matrix (Pitt and Peters 1981).
SKEW = 15.0 * np.pi / 64.0


def apparent_mass(variant: str = "pitt-peters") -> np.ndarray:
    """M, diagonal (3, 3), ordering (0, c, s) [-]."""
    return np.diag(APPARENT_MASS[variant])


def gain_matrix(X, lib=np):
    """Lt(X) of the ordering (0, c, s) for X = tan(chi/2) (numbers or CasADi)."""
    k = SKEW * X
    if lib is np:
        return np.array([[0.5, -k, 0.0], [k, 2.0 * (1.0 - X ** 2), 0.0], [0.0, 0.0, 2.0 * (1.0 + X ** 2)]])
    return ca.blockcat([[0.5, -k, 0.0], [k, 2.0 * (1.0 - X ** 2), 0.0], [0.0, 0.0, 2.0 * (1.0 + X ** 2)]])


def flow_parameters(lam0, mu, alpha_s, lib=np):
    """(lambda_i, v_T, v_m, X) for the total uniform inflow lam0 [-]: the induced part, the total
    flow, the mass-flow parameter and X = tan(chi/2) of the wake skew angle measured from the
    side the wake leaves on, chi = atan(mu / |lam0|) in [0, 90 deg] (module docstring, "Flow
    up through the disk")."""
    lam_i = lam0 + mu * lib.tan(alpha_s)
    v_t = lib.sqrt(mu ** 2 + lam0 ** 2 + LAMBDA_EPS ** 2)
    v_m = (mu ** 2 + lam0 * (lam0 + lam_i) + LAMBDA_EPS ** 2) / v_t
    # tan(chi/2) = sin chi / (1 + cos chi) = mu / (v_T + |lambda_0|), smooth through hover; |.|
    # carries the same regularisation as v_T (a kink-free switch where the mean flow through the
    # disk changes direction; for |lambda_0| >= 0.01 X changes by less than 5e-3 relative)
    X = mu / (v_t + lib.sqrt(lam0 ** 2 + LAMBDA_EPS ** 2))
    return lam_i, v_t, v_m, X


def inflow_rate(lam, loads, mu, alpha_s, variant: str = "pitt-peters"):
    """d/dpsi [lambda_0, lambda_c, lambda_s] (CasADi) for inflow states lam (3,) and the rotor's
    loads [C_T, C_c, C_s] (3,) at advance ratio mu and shaft tilt alpha_s [rad]."""
    lam_i, v_t, v_m, X = flow_parameters(lam[0], mu, alpha_s, ca)
    induced = ca.vertcat(lam_i, lam[1], lam[2])
    V = ca.diag(ca.vertcat(v_t, v_m, v_m))
    L = gain_matrix(X, ca)
    resistance = ca.mtimes(V, ca.solve(L, induced))
    return ca.solve(ca.DM(apparent_mass(variant)), loads - resistance)


def steady_inflow(loads, mu: float, alpha_s: float, iterations: int = 200) -> np.ndarray:
    """The steady states [lambda_0, lambda_c, lambda_s] for fixed loads [C_T, C_c, C_s]: the
    fixed point of lambda = Lt V^-1 C (with lambda_0 = lambda_i - mu tan alpha_s), by iteration
    from the momentum value averaged with the previous iterate (in hover the plain map
    lambda -> C_T / (2 lambda) has slope -1 and would oscillate; averaged, its slope is 0)."""
    loads = np.asarray(loads, float)
    lam = np.array([np.sqrt(max(abs(loads[0]), 1e-6) / 2.0) - mu * np.tan(alpha_s), 0.0, 0.0])
    for _ in range(iterations):
        _, v_t, v_m, X = flow_parameters(lam[0], mu, alpha_s)
        induced = gain_matrix(X) @ (loads / np.array([v_t, v_m, v_m]))
        lam = 0.5 * (lam + np.array([induced[0] - mu * np.tan(alpha_s), induced[1], induced[2]]))
    return lam

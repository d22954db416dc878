"""The pipeline for one point: rotor -> blade model -> periodic problem -> orbit -> Floquet.

    result = stability_point(rotor, OperatingPoint.from_degrees(mu=0.3, alpha_s_deg=16,
                             theta0_deg=3), BladeSpec("rigid-flap-lag", "linear"),
                             method=Collocation())
    result.lag_mode.damping_per_s
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field, replace

import numpy as np

from casrotor.blade.defaults import default_collocation
from casrotor.blade.point import blade_model, periodic_problem, solve_and_analyse
from casrotor.blade.span_remap import STATE_NAMES_KEY, STATION_RADII_KEY, remap_orbit
from casrotor.blade.spec import BladeSpec, NamedBlade
from casrotor.floquet.analysis import FloquetResult
from casrotor.periodic.orbit import PeriodicOrbit
from casrotor.rotor.operating import OperatingPoint
from casrotor.rotor.params import Rotor


@dataclass(frozen=True)
class StabilityResult(NamedBlade):
    """One stability point in rotor terms: the orbit, its Floquet modes, thrust and inflow."""

    operating_point: OperatingPoint
    blade: BladeSpec
    orbit: PeriodicOrbit
    floquet: FloquetResult
    wall_time_s: float
    accuracy: dict = field(default_factory=dict)

    @property
    def lag_mode(self):
        """The mode labelled lag-1 (KeyError if the labelling found none)."""
        return self.floquet.mode("lag-1")

    @property
    def lag_damping_per_s(self) -> float:
        """Damping of lag-1 [1/s], NaN when no mode carries that label (a coarse mesh or a
        stall point can leave every structural eigenvalue to other kinds): such a point is a
        gap in a curve, not the end of a branch."""
        try:
            return self.lag_mode.damping_per_s
        except KeyError:
            return float("nan")

    @property
    def thrust_coefficient(self) -> float:
        return float(self.orbit.averages[0])

    @property
    def inflow_ratio(self) -> float:
        return float(self.orbit.z[0])

    @property
    def method(self) -> str:
        return self.orbit.method.name

    def as_dict(self) -> dict:
        op = self.operating_point
        lag = self.lag_mode
        return {
            "structure": self.structure, "aero": self.aero, "method": self.method,
            "mu": op.mu, "theta0_deg": float(np.degrees(op.theta0)),
            "alpha_s_deg": float(np.degrees(op.alpha_s)), "coupling": op.coupling, "G": op.G,
            "lag_damping_per_s": lag.damping_per_s, "lag_frequency_per_rev": lag.frequency_per_rev,
            "thrust_coefficient": self.thrust_coefficient, "inflow_ratio": self.inflow_ratio,
            "converged": bool(self.orbit.converged),
            "periodicity_residual": self.orbit.periodicity_residual,
            "iterations": self.orbit.stats.get("iterations"),
            "wall_time_s": self.wall_time_s, "accuracy": self.accuracy,
            "modes": [m.as_dict() for m in self.floquet.modes],
        }


def stability_point(rotor: Rotor, op: OperatingPoint, blade: BladeSpec = BladeSpec(), *,
                    method=None, guess=None, tol: float | None = None) -> StabilityResult:
    """Solve the periodic orbit at ``op`` and its Floquet stability. ``guess``: a previous
    PeriodicOrbit (warm start) or None. Raises ConvergenceError if the orbit does not converge.
    ``tol`` [1/s]: if given, estimate the damping error of every discretisation (time mesh,
    spanwise quadrature, modes per motion) and refine the dominant one until their sum is below
    it (casrotor.blade.certificate); the result's accuracy dict says whether it was met
    (``certified``)."""
    method = default_collocation(blade.aero) if method is None else method
    if tol is not None:
        from casrotor.blade.certificate import certify_point
        return certify_point(lambda m, b, g: stability_point(rotor, op, b, method=m, guess=g),
                             method, blade, tol, guess)
    start = time.perf_counter()
    model = blade_model(rotor, blade)
    problem = periodic_problem(model, op)
    if guess is not None and np.shape(guess.x_nodes)[1] != model.n_x:
        # an orbit on other spanwise stations or with fewer modes starts this one (stall states
        # interpolated along the span, added modes at rest: casrotor.blade.span_remap); one of
        # another structure cannot
        guess = remap_orbit(guess, model.state_names, model.stations)
    orbit, floquet, accuracy = solve_and_analyse(model, problem, method, guess)
    orbit = replace(orbit, stats=orbit.stats | {STATE_NAMES_KEY: model.state_names,
                                                STATION_RADII_KEY: np.asarray(model.stations, float)})
    return StabilityResult(op, blade, orbit, floquet, time.perf_counter() - start, accuracy)

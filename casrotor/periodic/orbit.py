"""The solved periodic orbit: states on the mesh, unknowns, averages, solver statistics."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.interpolate import CubicSpline


@dataclass(frozen=True)
class PeriodicOrbit:
    """A periodic solution x(t), 0 <= t <= T.

    t_nodes, x_nodes: mesh nodes (K+1 of them, last = first + T) and the states there
    (K+1, n_x). t_dense, x_dense: a finer sampling used by ``sample``. z: solved unknowns;
    averages: period averages of the problem's outputs; p: parameters it was solved for;
    method: the discretisation object that produced it (it also forms the transition matrix).
    stats: iterations, wall time, solver status, residuals.
    """

    t_nodes: np.ndarray
    x_nodes: np.ndarray
    t_dense: np.ndarray
    x_dense: np.ndarray
    z: np.ndarray
    averages: np.ndarray
    p: np.ndarray
    period: float
    method: object
    converged: bool
    stats: dict = field(default_factory=dict)

    @property
    def periodicity_residual(self) -> float:
        """max |x(T) - x(0)| as computed by the method (inf-norm of its periodicity equations)."""
        return float(self.stats.get("periodicity_residual", np.nan))

    def sample(self, t) -> np.ndarray:
        """States at times t (any values; periodic), shape (len(t), n_x), by periodic cubic
        interpolation of the dense samples (for warm starts and plots, not for Floquet)."""
        t = np.mod(np.atleast_1d(np.asarray(t, dtype=float)), self.period)
        td, xd = self.t_dense, self.x_dense
        order = np.argsort(td)
        td, xd = td[order], xd[order]
        keep = np.concatenate([[True], np.diff(td) > 1e-12 * self.period])
        td, xd = td[keep], xd[keep]
        if td[0] > 0.0:
            td = np.concatenate([[0.0], td])
            xd = np.vstack([self.x_nodes[:1], xd])
        if td[-1] >= self.period - 1e-12 * self.period:
            td, xd = td[:-1], xd[:-1]
        td = np.append(td, self.period)
        xd = np.vstack([xd, xd[:1]])
        return CubicSpline(td, xd, axis=0, bc_type="periodic")(t)


def extrapolate(older: PeriodicOrbit, newer: PeriodicOrbit, ratio: float) -> PeriodicOrbit | None:
    """Secant predictor newer + ratio (newer - older), the start of a continuation step: with
    ratio = (next value - newer's value) / (newer's value - older's value) its error is of
    second order in the step instead of first. Only between orbits of the same discretisation
    (same mesh, so the arrays correspond point by point); None otherwise. The result is a
    guess (converged False), not a solution."""
    same = (older.method == newer.method and older.period == newer.period
            and np.shape(older.x_nodes) == np.shape(newer.x_nodes)
            and np.shape(older.x_dense) == np.shape(newer.x_dense)
            and np.shape(older.z) == np.shape(newer.z)
            and np.allclose(older.t_dense, newer.t_dense, rtol=0.0, atol=1e-12 * newer.period))
    if not same or not np.isfinite(ratio):
        return None
    line = lambda a, b: np.asarray(b) + ratio * (np.asarray(b) - np.asarray(a))  # noqa: E731
    stats = {"predicted": True}
    xa, xb = older.stats.get("collocation_states"), newer.stats.get("collocation_states")
    if xa is not None and xb is not None:
        if np.shape(xa) != np.shape(xb):
            return None
        stats["collocation_states"] = line(xa, xb)
    return PeriodicOrbit(t_nodes=newer.t_nodes, x_nodes=line(older.x_nodes, newer.x_nodes),
                         t_dense=newer.t_dense, x_dense=line(older.x_dense, newer.x_dense),
                         z=line(older.z, newer.z), averages=line(older.averages, newer.averages),
                         p=newer.p, period=newer.period, method=newer.method, converged=False,
                         stats=stats)

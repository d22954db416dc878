"""One blade passage in blade coordinates: collocation with the twisted boundary condition
X(Delta) = P X(0) (docs/theory/rotor_level.md, "One passage").

The multiblade frame makes the passage an ordinary periodic problem but couples every
coordinate of a blade state with every other (dense (N n)^2 point blocks). In blade coordinates
the point blocks stay block-diagonal plus the inflow coupling; only the boundary condition
changes, from x_N = x_0 to x_N = P x_0 with P the blade shift (casrotor.rotorsystem.passage).
The collocation equations of casrotor.periodic.collocation differ from these in the wrap rows
of the continuity equations only, end_{N-1} - x_0, so here

    g_twisted(w) = g(w) + S w,    S = (I - P) on (wrap rows, columns of x_0),

and its Jacobian is the layer's J + S (a constant), solved by the same IPOPT setup
(casrotor.periodic.ipopt). The transition factors are the layer's per-interval factors,
turned into multiblade-frame factors B(t_{k+1})^-1 Phi_k B(t_k) (B(Delta) = P B(0) for odd N),
whose product is T(0)^-1 P^-1 Phi(Delta) T(0), similar to the passage operator, with mode
histories in the fixed frame (frequency resolution and names as for the multiblade route).
Odd N and dynamic inflow (no unknowns z) only.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import casadi as ca
import numpy as np

from casrotor.errors import ConvergenceError, InputError
from casrotor.periodic.cache import SOLVERS
from casrotor.periodic.collocation import Collocation
from casrotor.periodic.ipopt import equation_solver
from casrotor.periodic.orbit import PeriodicOrbit
from casrotor.rotorsystem.block_factors import bordered_factors
from casrotor.rotorsystem.multiblade import state_transformation
from casrotor.rotorsystem.passage import permutation


@dataclass(frozen=True)
class TwistedCollocation:
    """Collocation (``base``, on the passage) of the rotor ``model`` (blade frame, identical
    blades, odd N, dynamic inflow) with x(Delta) = P x(0)."""

    base: Collocation
    model: object
    name: str = "collocation (one passage, blade coordinates)"

    def __post_init__(self):
        m = self.model
        if m.frame != "blade" or not m.identical or m.n_blades % 2 == 0 or m.inflow != "dynamic":
            raise InputError("the twisted passage needs identical blades in blade coordinates, odd N, dynamic inflow")

    def __hash__(self):
        return hash((self.base, id(self.model)))

    @property
    def intervals(self) -> int:
        return self.base.intervals

    def _twist(self, problem):
        lay = self.base.layout(problem)
        nx, N = problem.n_x, self.base.intervals
        D = np.eye(nx) - permutation(self.model)
        r, c = np.nonzero(D)
        rows = lay.continuity_rows + (N - 1) * nx + r
        order = np.lexsort((rows, c))  # a DM's nonzeros are in column-major order
        sp = ca.Sparsity.triplet(lay.closure_rows, lay.n_w, rows[order].tolist(), c[order].tolist())
        return ca.DM(sp, D[r, c][order])

    def solver(self, problem):
        """The IPOPT solver of the twisted equations (built once per problem and mesh)."""
        return SOLVERS.get(problem.rhs, ("twisted", problem.period, self.base), lambda: self._build_solver(problem))

    def _build_solver(self, problem):
        _, JG, _, (w, p, g) = self.base.residual_functions(problem)
        S = self._twist(problem)
        g_t = g + ca.mtimes(S, w)
        gj, J = JG(w, p)
        JGt = ca.Function("twisted_jac_g", [w, p], [gj + ca.mtimes(S, w), J + S], ["x", "p"], ["g", "jac_g_x"])
        return equation_solver(w, p, g_t, JGt, tol=self.base.tol, max_iter=self.base.max_iter, options=self.base.ipopt)

    def solve(self, problem, start_states, *, raise_on_failure: bool = True) -> PeriodicOrbit:
        """Solve from ``start_states``: a function t -> rotor state (e.g. blades on a single-blade
        orbit, casrotor.rotorsystem.problem.states_from_blade)."""
        base, lay = self.base, self.base.layout(problem)
        nodes, tc = base.times(problem.period)
        xn = np.array([start_states(t) for t in nodes[:-1]])
        xc = np.array([start_states(t) for t in tc.reshape(-1)])
        solver = self.solver(problem)
        start = time.perf_counter()
        sol = solver(x0=lay.pack(xn, xc, np.zeros(0)), p=problem.p, lbg=0, ubg=0)
        wall = time.perf_counter() - start
        st = solver.stats()
        w = np.asarray(sol["x"]).reshape(-1)
        residual = float(np.max(np.abs(np.asarray(sol["g"]))))
        ok = bool(st.get("success", False)) and residual < max(1e3 * base.tol, 1e-8)
        stats = {"iterations": int(st.get("iter_count", -1)), "status": st.get("return_status", "?"),
                 "wall_time_s": wall, "periodicity_residual": residual, "solver": "ipopt"}
        if not ok and raise_on_failure:
            raise ConvergenceError(f"twisted passage collocation did not converge: IPOPT {stats['status']}, "
                                   f"max residual {residual:.2e}", stats=stats)
        xn, xc, z, _ = lay.unpack(w)
        N, d, nx = base.intervals, base.degree, problem.n_x
        t_dense = np.concatenate([nodes[:-1, None], tc], axis=1).reshape(-1)
        x_dense = np.concatenate([xn[:, None, :], xc.reshape(N, d, nx)], axis=1).reshape(-1, nx)
        end = permutation(self.model) @ xn[0]
        return PeriodicOrbit(t_nodes=nodes, x_nodes=np.vstack([xn, end]), t_dense=t_dense, x_dense=x_dense,
                             z=z, averages=np.zeros(0), p=np.asarray(problem.p, float), period=problem.period,
                             method=self, converged=ok, stats=stats | {"collocation_states": xc})

    def transition_factors(self, problem, orbit):
        """(node times, multiblade-frame factors) over the passage (module docstring); the
        blade-coordinate factors by the bordered block solve (casrotor.rotorsystem.block_factors,
        the layer's factors to round-off at a ninth of the dense solve's operations)."""
        m = self.model
        nodes, _ = self.base.times(problem.period)
        factors = bordered_factors(self.base, problem, orbit, m.n_blades, m.n_per_blade, m.n_inflow)
        B = [state_transformation(t, m.n_blades, m.n_per_blade, m.n_inflow) for t in nodes]
        return nodes, [B[k + 1][1] @ f @ B[k][0] for k, f in enumerate(factors)]

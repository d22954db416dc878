"""The collocation equations condensed onto the node states: interval states eliminated.

The collocation equations of casrotor.periodic.collocation on interval k (step h = T / N,
coefficients C, D, B of casrotor.periodic.layout) are

    R_kr = C_0r x_k + sum_j C_(j+1)r X_kj - h f(X_kr, t_kr, z, p) = 0     (r = 1..d),
    E_k  = D_0 x_k + sum_j D_(j+1) X_kj = x_(k+1)                           (continuity),
    S_k  = S_(k-1) + h sum_r B_r h(X_kr, t_kr, z, p)                        (running sums),
    closure(z, S_(N-1) / T, p) = 0.

For given (x_k, z) the d n_x equations R_k = 0 fix the interval's collocation states X_k; they
are solved here by Newton/chord steps on the dense interval block A_k = dR_k/dX_k = C^T (x) I
- h diag(J_kr), J_kr = df/dx at the points (all N intervals at once, one LU per interval). What
remains are the unknowns v = [vec x (n_x N); z; vec S (n_h N)] and the equations
c = [E_k(x_k, z) - x_(k+1); S_k - S_(k-1) - q_k(x_k, z); closure], square again, whose
Jacobian follows from the implicit-function theorem (exact, no finite differences):

    dX_k/dx_k = -A_k^-1 (C_0 (x) I) = -Y_k,   dX_k/dz = -A_k^-1 dR_k/dz = -Yz_k,
    dE_k/dx_k = D_0 I - (D^T (x) I) Y_k = Phi_k        (the Floquet factor of interval k),
    dE_k/dz   = -(D^T (x) I) Yz_k,
    dq_k/dx_k = -h sum_r B_r H_kr Y_kr,  dq_k/dz = h sum_r B_r (Hz_kr - H_kr Yz_kr),

with H = dh/dx, Hz = dh/dz and Y_kr the rows of Y_k of point r. The block sparsity is cyclic:
interval k couples x_k, x_(k+1), z and S_(k-1), S_k only. Where each block of v and c sits:
``CondensedLayout``. The solver: casrotor.periodic.condensed_solve.
"""

from __future__ import annotations

from dataclasses import dataclass

import casadi as ca
import numpy as np
import scipy.linalg

from casrotor.errors import ConvergenceError
from casrotor.periodic.layout import collocation_coefficients
from casrotor.periodic.points import mapped, point_functions
from casrotor.periodic.problem import PeriodicProblem

# Newton on the interval blocks stops when the collocation residual is below this fraction of
# the outer tolerance: then its error in the condensed equations (of the order of the residual
# times |D^T A^-1| ~ 1) is negligible against what IPOPT is asked to reach.
INNER_FRACTION = 1e-3
# ... or when the step no longer shrinks (round-off floor: a few ulp of the states), or the
# residual stops falling within STALL_BAND of the target (its round-off floor: on the largest
# model max |R| stalls at 1.3e-13 to 1.6e-13, against a target of 1e-13 at tol = 1e-10).
STEP_FLOOR = 1e-14
STALL_BAND = 100.0
INNER_MAX_ITER = 25


@dataclass(frozen=True)
class CondensedLayout:
    """Offsets in v = [vec x (n_x N); z (n_z); vec S (n_h N)] and c = [continuity (n_x N);
    running sums (n_h N); closure (n_z)] (running sums only with unknowns z, as in the full
    layout)."""

    n_x: int
    n_z: int
    n_h: int
    intervals: int

    @property
    def n_s(self) -> int:
        return self.n_h * self.intervals if self.n_z else 0

    @property
    def unknowns(self) -> int:
        return self.n_x * self.intervals

    @property
    def sums(self) -> int:
        return self.unknowns + self.n_z

    @property
    def n_v(self) -> int:
        return self.sums + self.n_s

    def unpack(self, v):
        """(x (N, n_x), z (n_z,), S (N, n_h))."""
        v = np.asarray(v, float).reshape(-1)
        x = v[:self.unknowns].reshape(self.intervals, self.n_x)
        S = v[self.sums:].reshape(self.intervals, self.n_h) if self.n_z else np.zeros((self.intervals, 0))
        return x, v[self.unknowns:self.sums], S


class Linearisation:
    """The interval blocks linearised at states X (N, d, n_x): point Jacobians J = d[f; h]/d(x, z)
    (N, d, n_x + n_h, n_x + n_z) and the LU factors of the interval matrices A = C^T (x) I
    - h diag(df/dx) (LAPACK getrf per interval: ~7x cheaper than a batched inverse on the
    largest model; one factorisation serves every later chord step and the derivative
    blocks)."""

    def __init__(self, X, J, A):
        """A: the interval matrices, an iterable of (d n_x, d n_x) arrays that are factored in
        place (each is fresh: CondensedSystem.interval_matrices)."""
        self.X, self.J = X, J
        self.lu = [scipy.linalg.lu_factor(a, overwrite_a=True, check_finite=False) for a in A]

    def solve(self, rhs) -> np.ndarray:
        """A_k^-1 rhs_k for rhs (N, d n_x) or (N, d n_x, m)."""
        return np.stack([scipy.linalg.lu_solve(f, b, check_finite=False) for f, b in zip(self.lu, rhs)])


class IntervalSolution:
    """The collocation states X (N, d, n_x) of every interval for one (x, z, p), the rhs and
    integrands FH (N, d, n_x + n_h) there, the Newton ``iterations`` and the point-Jacobian
    evaluations ``linearisations`` they took; ``lin``, Y, Yz are filled on demand by
    CondensedSystem.derivatives."""

    def __init__(self, X, FH, iterations, linearisations):
        self.X, self.FH, self.iterations, self.linearisations = X, FH, iterations, linearisations
        self.lin = self.Y = self.Yz = None


class CondensedSystem:
    """The condensed equations c(v, p) of one problem on one collocation mesh (``method`` a
    Collocation: intervals, degree, scheme, jit), their Jacobian, and the interval solves."""

    def __init__(self, method, problem: PeriodicProblem):
        self.problem, self.method = problem, method
        nx, N, d = problem.n_x, method.intervals, method.degree
        self.nx, self.nz, self.nh, self.N, self.d = nx, problem.n_z, problem.n_h, N, d
        self.layout = CondensedLayout(nx, problem.n_z, problem.n_h, N)
        _, self.C, self.D, self.B = collocation_coefficients(d, method.scheme)
        self.h = problem.period / N
        self.tc = method.times(problem.period)[1]
        nominal, jacobian, block = point_functions(problem, method.jit)
        self.nominal, self.point = mapped(nominal, N * d), mapped(jacobian, N * d)
        sx_nominal, sx_jacobian, _ = point_functions(problem, False)   # (compiled ones have no count)
        self.cost_ratio = max(2.0, sx_jacobian.n_instructions() / max(sx_nominal.n_instructions(), 1))
        self.brow, self.bcol = (np.asarray(a) for a in block.get_triplet())
        self.block_shape = (block.size1(), block.size2())
        self.coll = np.kron(self.C[1:].T, np.eye(nx))            # C^T (x) I, rows (r, i), cols (j, i')
        self.dRx = np.kron(self.C[0][:, None], np.eye(nx))       # dR/dx_k, (d nx, nx)
        self.dEX = np.kron(self.D[1:][None, :], np.eye(nx))      # dE/dX, (nx, d nx)
        if self.nz:
            zs, a, ps = ca.MX.sym("z", self.nz), ca.MX.sym("a", self.nh), ca.MX.sym("p", len(problem.p))
            c = problem.closure(zs, a, ps)
            self.closure = ca.Function("closure_jac", [zs, a, ps], [c, ca.jacobian(c, zs), ca.jacobian(c, a)])

    # ------------------------------------------------------------------ interval solves
    def _args(self, X, z, p):
        M = self.N * self.d
        return (X.reshape(M, self.nx).T, self.tc.reshape(1, -1), np.tile(z[:, None], (1, M)),
                np.tile(p[:, None], (1, M)))

    def values(self, X, z, p) -> np.ndarray:
        """fh = [f; h] (N, d, n_x + n_h) at the collocation states X (N, d, n_x)."""
        return np.asarray(self.nominal(*self._args(X, z, p))).T.reshape(self.N, self.d, -1)

    def linearise(self, X, z, p) -> Linearisation:
        """The point Jacobians and LU-factored interval matrices at X."""
        M, nx = self.N * self.d, self.nx
        _, nz = self.point(*self._args(X, z, p))
        J = np.zeros((M,) + self.block_shape)
        J[:, self.brow, self.bcol] = np.asarray(nz).T
        J = J.reshape((self.N, self.d) + self.block_shape)
        return Linearisation(X, J, self.interval_matrices(J))

    def interval_matrices(self, J):
        """The interval matrices A_k = C^T (x) I - h diag(J_k1 .. J_kd) (d n_x, d n_x), one
        fresh array per interval, made as they are factored: the LU factors are then the only
        N-fold copy (the whole stack at once and its temporaries were 4 N (d n_x)^2 doubles, ~490
        MB at 109 states). Same arithmetic as the stacked form: off the diagonal blocks A is C^T (x) I,
        on them C^T (x) I - h J."""
        nx = self.nx
        for k in range(self.N):
            A = self.coll.copy()
            for r in range(self.d):
                A[r * nx:(r + 1) * nx, r * nx:(r + 1) * nx] -= self.h * J[k, r, :nx, :nx]
            yield A

    def residual(self, x, X, F):
        """R (N, d, n_x): the collocation residuals of intervals with start states x (N, n_x)."""
        return (self.C[0][None, :, None] * x[:, None, :] + np.einsum("jr,kji->kri", self.C[1:], X)
                - self.h * F)

    def solve_intervals(self, x, z, p, X0, tol: float, lin: Linearisation | None = None) -> IntervalSolution:
        """R_k(x_k, X_k) = 0 for all intervals from X0 (N, d, n_x) until max |R| <=
        INNER_FRACTION tol (or the step is at round-off): chord steps with the factored interval
        matrices of ``lin`` (a nearby linearisation), re-linearised at the current states when
        none is given or the chord steps converge too slowly for their cost (then the steps
        are Newton's; CondensedSystem._relinearise). ConvergenceError after INNER_MAX_ITER steps or on non-finite values."""
        X = np.array(X0, float)
        nx, d = self.nx, self.d
        last_err, last_step, n_lin = np.inf, np.inf, 0
        for it in range(INNER_MAX_ITER + 1):
            FH = self.values(X, z, p)
            R = self.residual(x, X, FH[:, :, :nx])
            err = float(np.max(np.abs(R))) if R.size else 0.0
            if not np.isfinite(err):
                break
            target = INNER_FRACTION * tol
            stalled = err <= STALL_BAND * target and err > 0.5 * last_err   # round-off floor reached
            if err <= target or stalled or last_step <= STEP_FLOOR * (1.0 + float(np.max(np.abs(X)))):
                sol = IntervalSolution(X, FH, it, n_lin)
                if lin is not None and lin.X is X:
                    sol.lin = lin
                return sol
            if lin is None or self._relinearise(err, last_err, INNER_FRACTION * tol):
                lin, n_lin = self.linearise(X, z, p), n_lin + 1
            step = lin.solve(R.reshape(self.N, d * nx)).reshape(X.shape)
            X = X - step
            last_err, last_step = err, float(np.max(np.abs(step)))
        raise ConvergenceError(f"condensed collocation: interval Newton did not converge (|R| = {err:.1e})")

    def _relinearise(self, err: float, last_err: float, target: float) -> bool:
        """Whether a Newton step (a new linearisation) is cheaper than chord steps at the
        observed rate err / last_err: more remaining chord steps than ``self.cost_ratio``
        (point-Jacobian instructions per rhs instruction; a deterministic proxy for the cost
        ratio, so that the iteration path never depends on the machine's load)."""
        rate = err / last_err if np.isfinite(last_err) and last_err > 0 else 0.0
        if rate >= 1.0:
            return True
        if rate <= 0.0:
            return False
        return np.log(target / err) / np.log(rate) > self.cost_ratio

    def derivatives(self, sol: IntervalSolution, z, p) -> IntervalSolution:
        """Fill sol.lin (linearised at sol.X), sol.Y = A^-1 dR/dx_k (N, d n_x, n_x) and
        sol.Yz = A^-1 dR/dz (N, d n_x, n_z)."""
        if sol.Y is None:
            nx, nz, N, d = self.nx, self.nz, self.N, self.d
            if sol.lin is None:
                sol.lin = self.linearise(sol.X, z, p)
            dRz = -self.h * sol.lin.J[:, :, :nx, nx:].reshape(N, d * nx, nz)
            rhs = np.concatenate([np.broadcast_to(self.dRx, (N, d * nx, nx)), dRz], axis=2)
            Y = sol.lin.solve(rhs)
            sol.Y, sol.Yz = Y[:, :, :nx], Y[:, :, nx:]
        return sol

    def predict(self, sol: IntervalSolution, x_old, z_old, x, z):
        """First-order predictor of the interval states at (x, z) from a solution at (x_old,
        z_old) whose derivatives are known: X - Y dx - Yz dz (the implicit-function theorem)."""
        dX = -(sol.Y @ (x - x_old)[:, :, None])[..., 0]
        if self.nz:
            dX -= (sol.Yz @ (z - z_old))
        return sol.X + dX.reshape(sol.X.shape)

    # ------------------------------------------------------------------ condensed equations
    def equations(self, v, p, sol: IntervalSolution) -> np.ndarray:
        """c(v, p) at the interval solution ``sol`` of v's node states and unknowns."""
        x, z, S = self.layout.unpack(v)
        ends = self.D[0] * x + np.einsum("j,kji->ki", self.D[1:], sol.X)
        parts = [(ends - np.roll(x, -1, axis=0)).reshape(-1)]
        if self.nz:
            q = self.h * np.einsum("r,kra->ka", self.B, sol.FH[:, :, self.nx:])
            prev = np.vstack([np.zeros((1, self.nh)), S[:-1]])
            parts.append((S - prev - q).reshape(-1))
            parts.append(np.asarray(self.closure(z, S[-1] / self.problem.period, p)[0]).reshape(-1))
        return np.concatenate(parts)

    def jacobian_blocks(self, v, p, sol: IntervalSolution) -> list:
        """The nonzero blocks of dc/dv in the order of casrotor.periodic.condensed_pattern:
        [Phi (N, n_x, n_x), dE/dz (N, n_x, n_z), -dq/dx (N, n_h, n_x), -dq/dz (N, n_h, n_z),
        dclosure/dz, dclosure/dS_(N-1)] (the +-1 entries are constants of the pattern)."""
        _, z, S = self.layout.unpack(v)
        self.derivatives(sol, z, p)
        nx, N, d, h = self.nx, self.N, self.d, self.h
        Phi = self.D[0] * np.eye(nx)[None] - self.dEX[None] @ sol.Y
        blocks = [Phi]
        if self.nz:
            Hx, Hz = sol.lin.J[:, :, nx:, :nx], sol.lin.J[:, :, nx:, nx:]
            Yr, Yzr = sol.Y.reshape(N, d, nx, nx), sol.Yz.reshape(N, d, nx, self.nz)
            dqx = -h * np.einsum("r,krab,krbc->kac", self.B, Hx, Yr)
            dqz = h * np.einsum("r,krab->kab", self.B, Hz) - h * np.einsum("r,krab,krbc->kac", self.B, Hx, Yzr)
            _, cz, ca_ = self.closure(z, S[-1] / self.problem.period, p)
            blocks = [Phi, -self.dEX[None] @ sol.Yz, -dqx, -dqz, np.asarray(cz),
                      np.asarray(ca_) / self.problem.period]
        return blocks


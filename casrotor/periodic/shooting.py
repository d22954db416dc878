"""Periodic multiple shooting with a CasADi integrator (CVODES) and Newton's method.

Unknowns: the states at K segment starts and the problem's unknowns z. Equations: the
integrated end of segment k equals the start of segment k+1 (segment K wraps to 0, so
periodicity is built in) and the closure g(z, averages) = 0 with the averages from the
integrator's quadratures. Newton with a backtracking line search on the residual norm; the
Jacobian is kept for further (chord) steps while they contract fast or the residual is within
1e4 tol, and formed afresh when a kept one fails to decrease the residual.

Sensitivities come from the variational equations integrated alongside the states,

    Phi' = A Phi,  Phi(0) = I;   Phi_z' = A Phi_z + f_z,  Phi_z(0) = 0;
    (dq/dx0)' = h_x Phi,  (dq/dz)' = h_x Phi_z + h_z            (A = f_x, all on x(t)),

as one plain ODE (n_x (1 + n_x + n_z) states) without CVODES sensitivities: asking CasADi for
the integrator's Jacobian instead cost 25x (rigid) to 90x (flap-lag-torsion) a plain
integration; the augmented system costs ~5x. The blade dynamics are not stiff at the
tolerances used, so the default multistep method is Adams with functional iteration (no
Newton matrices: the augmented system's would need second derivatives of f); ``multistep``
"bdf" selects BDF with Newton iteration. Residuals (and the convergence test) always come from
the plain state integration; the Jacobian is formed only when a Newton step is taken.
Transition factors for Floquet analysis are the sensitivities d x(t_{k+1}) / d x(t_k),
optionally on a finer grid (`floquet_substeps` per segment) than the Newton problem uses.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

import casadi as ca
import numpy as np

from casrotor.errors import ConvergenceError, InputError
from casrotor.periodic.cache import SOLVERS
from casrotor.periodic.orbit import PeriodicOrbit
from casrotor.periodic.problem import PeriodicProblem


@dataclass(frozen=True)
class Shooting:
    """Multiple shooting: `segments` K, CVODES tolerances `abstol`, `reltol`, Newton residual
    tolerance `tol` (inf-norm), at most `max_iter` Newton steps; `samples` output points per
    segment for dense output; `floquet_substeps` transition factors per segment; `multistep`
    the CVODES method, "adams" (functional iteration) or "bdf" (Newton iteration). The default
    tolerances are 1e-12: with Adams at 1e-11 the rigid lag damping was 1.2e-9 1/s off a 1e-13
    reference, at 1e-12 2e-11 1/s (the former BDF default at 1e-11: 5e-10 1/s), for ~30% more
    steps. Two segments (with 16 dense samples and 16 Floquet factors each, 32 per period as
    with the former 8 x 4): the segment count does not change the accuracy, only the Newton
    work, and K = 1 or 2 was 1.0-4.6x cheaper than K = 8 at every point of the method study
    (docs/method_study.md); 2 rather than 1 as a hedge for strongly unstable orbits, where one
    long segment amplifies Newton's errors. `jit`: the integrators' right-hand sides (states and
    variational system) as compiled C, cached on disk (casrotor.periodic.compiled_dae; same
    arithmetic; needs a C compiler and multistep "adams")."""

    segments: int = 2
    abstol: float = 1e-12
    reltol: float = 1e-12
    tol: float = 1e-10
    max_iter: int = 40
    samples: int = 16
    floquet_substeps: int = 16
    name: str = "shooting"
    multistep: str = "adams"
    jit: bool = False

    def __post_init__(self):
        if self.segments < 1:
            raise InputError(f"shooting: segments must be >= 1, got {self.segments}")
        if not (self.abstol > 0 and self.reltol > 0 and self.tol > 0):
            raise InputError("shooting: tolerances must be positive")
        if self.multistep not in ("adams", "bdf"):
            raise InputError(f"shooting: multistep must be adams or bdf, got {self.multistep!r}")
        if self.jit and self.multistep != "adams":
            raise InputError("shooting: jit needs multistep='adams' (the compiled right-hand side carries no "
                             "exact derivatives for BDF's Newton matrices; casrotor.periodic.compiled_dae)")

    # ------------------------------------------------------------------ the method's family
    def refined(self) -> "Shooting":
        """The next discretisation of the accuracy certificate: integrator tolerances a hundred
        times tighter (relative tolerance floored at 1e-14) and twice the segments."""
        return replace(self, segments=2 * self.segments, abstol=self.abstol * 1e-2,
                       reltol=max(self.reltol * 1e-2, 1e-14))

    def describe(self) -> str:
        return f"shooting K={self.segments} tol={self.reltol:.0e}"

    def counterpart(self, collocation=None):
        """The other periodic method with the same iteration budget: ``collocation`` (a
        Collocation: the mesh to use) with this method's max_iter."""
        if collocation is None:
            raise InputError("shooting: the collocation counterpart needs the mesh (a Collocation) to use")
        return replace(collocation, max_iter=self.max_iter)

    # ------------------------------------------------------------------ integrators
    def prepare(self, problem: PeriodicProblem) -> None:
        """Build (with ``jit``: compile, or load from the disk cache) the integrators a solve and
        its Floquet analysis use, so that their cost can be timed apart from the solve."""
        self._segment_functions(problem)
        self._variational(problem, problem.period / (self.segments * self.floquet_substeps), False)
        self._integrator(problem, problem.period / self.segments, self.samples)

    def _options(self) -> dict:
        opts = {"abstol": self.abstol, "reltol": self.reltol, "max_num_steps": 200000, "quad_err_con": True}
        if self.multistep == "adams":
            opts |= {"linear_multistep_method": "adams", "nonlinear_solver_iteration": "functional"}
        return opts

    def _symbols(self, problem: PeriodicProblem):
        nx, nz = problem.n_x, problem.n_z
        return (ca.SX.sym("x", nx), ca.SX.sym("tau"), ca.SX.sym("t0"), ca.SX.sym("z", nz),
                ca.SX.sym("p", len(problem.p)))

    def _integrator(self, problem: PeriodicProblem, duration: float, samples: int):
        """Plain integration of the states (and quadratures) over `duration` from t0, output at
        `samples` equal steps; parameters [z; p; t0]."""
        key = ("int", problem.outputs, duration, samples, self.abstol, self.reltol, self.multistep, self.jit)
        return SOLVERS.get(problem.rhs, key, lambda: self._build_integrator(problem, duration, samples))

    def _build_integrator(self, problem: PeriodicProblem, duration: float, samples: int):
        x, tau, t0, z, p = self._symbols(problem)
        dae = {"x": x, "t": tau, "p": ca.vertcat(z, p, t0), "ode": problem.rhs(x, t0 + tau, z, p)}
        if problem.n_h:
            dae["quad"] = problem.outputs(x, t0 + tau, z, p)
        grid = list(np.linspace(0.0, duration, samples + 1)[1:])
        return ca.integrator("segment", "cvodes", self._compiled(dae, "shooting_rhs"), 0.0, grid, self._options())

    def _compiled(self, dae: dict, name: str) -> dict:
        """``dae`` itself, or with ``jit`` its right-hand sides as compiled C
        (casrotor.periodic.compiled_dae; same arithmetic)."""
        if not self.jit:
            return dae
        from casrotor.periodic.compiled_dae import compiled_dae
        return compiled_dae(dae, name)

    def _variational_rhs(self, problem: PeriodicProblem):
        """Symbols and right-hand sides of the variational system, after one common-
        subexpression elimination over all of them (shared by both variational integrators):
        (x, tau, t0, z, p, Phi, Phi_z, [f, A Phi, A Phi_z + f_z], [h, h_x Phi, h_x Phi_z + h_z])."""
        return SOLVERS.get(problem.rhs, ("var_rhs", problem.outputs), lambda: self._build_variational_rhs(problem))

    def _build_variational_rhs(self, problem: PeriodicProblem):
        nx, nz, nh = problem.n_x, problem.n_z, problem.n_h
        x, tau, t0, z, p = self._symbols(problem)
        t = t0 + tau
        Phi, Phiz = ca.SX.sym("Phi", nx, nx), ca.SX.sym("Phiz", nx, nz)
        f = problem.rhs(x, t, z, p)
        A = ca.jacobian(f, x)
        ode = [f, ca.vec(ca.mtimes(A, Phi)), ca.vec(ca.mtimes(A, Phiz) + ca.jacobian(f, z))]
        quad = []
        if nh:
            h = problem.outputs(x, t, z, p)
            hx = ca.jacobian(h, x)
            quad = [h, ca.vec(ca.mtimes(hx, Phi)), ca.vec(ca.mtimes(hx, Phiz) + ca.jacobian(h, z))]
        out = ca.cse(ode + quad)
        return x, tau, t0, z, p, Phi, Phiz, out[:3], out[3:]

    def _variational(self, problem: PeriodicProblem, duration: float, with_z: bool):
        """Integrator of the states with the variational equations over `duration`: augmented
        state [x; vec Phi; vec Phi_z] (Phi_z only `with_z`), quadratures [q; vec dq/dx0;
        vec dq/dz] (if the problem has outputs and `with_z`); parameters [z; p; t0]."""
        key = ("var", problem.outputs, duration, with_z, self.abstol, self.reltol, self.multistep, self.jit)
        return SOLVERS.get(problem.rhs, key, lambda: self._build_variational(problem, duration, with_z))

    def _build_variational(self, problem: PeriodicProblem, duration: float, with_z: bool):
        x, tau, t0, z, p, Phi, Phiz, ode, quad = self._variational_rhs(problem)
        xa, rhs = [x, ca.vec(Phi)], ode[:2]
        if with_z and problem.n_z:
            xa.append(ca.vec(Phiz))
            rhs.append(ode[2])
        dae = {"x": ca.vertcat(*xa), "t": tau, "p": ca.vertcat(z, p, t0), "ode": ca.vertcat(*rhs)}
        if with_z and quad:
            dae["quad"] = ca.vertcat(*quad)
        dae = self._compiled(dae, "shooting_var_z" if with_z else "shooting_var")
        return ca.integrator("variational", "cvodes", dae, 0.0, [duration], self._options())

    def _segment_functions(self, problem: PeriodicProblem):
        """Maps over the K segments of (x0, z, p, t0): ``plain`` -> (x_end, q_end) and ``sens``
        -> (dx_end/dx0, dx_end/dz, dq_end/dx0, dq_end/dz) from the variational equations."""
        return SOLVERS.get(problem.rhs, ("seg", problem.outputs, problem.period, self),
                           lambda: self._build_segment_functions(problem))

    def _build_segment_functions(self, problem: PeriodicProblem):
        nx, nz, nh, K = problem.n_x, problem.n_z, problem.n_h, self.segments
        dur = problem.period / K
        x0, z = ca.MX.sym("x0", nx), ca.MX.sym("z", nz)
        p, t0 = ca.MX.sym("p", len(problem.p)), ca.MX.sym("t0")
        out = self._integrator(problem, dur, 1)(x0=x0, p=ca.vertcat(z, p, t0))
        qf = out["qf"] if nh else ca.MX(nh, 1)
        plain = ca.Function("segment_end", [x0, z, p, t0], [out["xf"], qf]).map(K)
        V = self._variational(problem, dur, True)
        a0 = ca.vertcat(x0, ca.vec(ca.DM.eye(nx)), ca.DM.zeros(nx * nz))
        va = V(x0=a0, p=ca.vertcat(z, p, t0))
        xf = va["xf"]
        dxx = ca.reshape(xf[nx:nx + nx * nx], nx, nx)
        dxz = ca.reshape(xf[nx + nx * nx:], nx, nz)
        if nh:
            vq = va["qf"]
            dqx = ca.reshape(vq[nh:nh + nh * nx], nh, nx)
            dqz = ca.reshape(vq[nh + nh * nx:], nh, nz)
        else:
            dqx, dqz = ca.MX(0, nx), ca.MX(0, nz)
        sens = ca.Function("segment_sens", [x0, z, p, t0], [dxx, dxz, dqx, dqz]).map(K)
        return plain, sens

    def _unpack(self, problem: PeriodicProblem, w):
        nx, K = problem.n_x, self.segments
        X = w[:nx * K].reshape(K, nx)
        z = w[nx * K:]
        t0 = np.arange(K) * problem.period / K
        args = (X.T, np.tile(z[:, None], (1, K)), np.tile(problem.p[:, None], (1, K)), t0[None, :])
        return X, z, args

    def _residual(self, problem: PeriodicProblem, w):
        """Shooting residual from the plain integration; also the raw segment quadratures."""
        nx, nz, K = problem.n_x, problem.n_z, self.segments
        X, z, args = self._unpack(problem, w)
        plain, _ = self._segment_functions(problem)
        xf, qf = (np.asarray(o) for o in plain(*args))
        r = np.empty(nx * K + nz)
        r[:nx * K] = (xf - np.roll(X, -1, axis=0).T).T.reshape(-1)
        if nz:
            g, _, _ = self._closure_function(problem)(z, qf.sum(axis=1) / problem.period, problem.p)
            r[nx * K:] = np.asarray(g).reshape(-1)
        return r, qf

    def _jacobian(self, problem: PeriodicProblem, w, qf):
        """Shooting Jacobian (dense; K nx + nz unknowns) from the variational equations."""
        nx, nz, K = problem.n_x, problem.n_z, self.segments
        X, z, args = self._unpack(problem, w)
        _, sens = self._segment_functions(problem)
        dxx, dxz, dqx, dqz = (np.asarray(o) for o in sens(*args))
        n = nx * K + nz
        J = np.zeros((n, n))
        for k in range(K):
            nxt = (k + 1) % K
            J[k * nx:(k + 1) * nx, k * nx:(k + 1) * nx] += dxx[:, k * nx:(k + 1) * nx]
            J[k * nx:(k + 1) * nx, nxt * nx:(nxt + 1) * nx] -= np.eye(nx)
            if nz:
                J[k * nx:(k + 1) * nx, nx * K:] = dxz[:, k * nz:(k + 1) * nz]
        if nz:
            total = qf.sum(axis=1) / problem.period
            _, gz, ga = (np.asarray(o) for o in self._closure_function(problem)(z, total, problem.p))
            J[nx * K:, nx * K:] = gz + ga @ (dqz.reshape(len(total), K, nz).sum(axis=1) / problem.period)
            for k in range(K):
                J[nx * K:, k * nx:(k + 1) * nx] = ga @ dqx[:, k * nx:(k + 1) * nx] / problem.period
        return J

    def _closure_function(self, problem: PeriodicProblem):
        """(z, avg, p) -> (g, dg/dz, dg/davg) of the problem's closure."""
        def build():
            z = ca.MX.sym("z", problem.n_z)
            a = ca.MX.sym("a", problem.n_h)
            p = ca.MX.sym("p", len(problem.p))
            g = problem.closure(z, a, p)
            return ca.Function("closure_jac", [z, a, p], [g, ca.jacobian(g, z), ca.jacobian(g, a)])
        return SOLVERS.get(problem.closure, ("closure",), build)

    def times(self, period: float):
        return np.arange(self.segments + 1) * period / self.segments

    def initial_guess(self, problem: PeriodicProblem, guess=None):
        nodes = self.times(problem.period)[:-1]
        if isinstance(guess, PeriodicOrbit):
            same = (len(guess.t_nodes) == self.segments + 1 and guess.period == problem.period
                    and np.allclose(guess.t_nodes[:-1], nodes, rtol=0.0, atol=1e-12 * problem.period))
            # the orbit's own node states when they are on this grid (interpolating the dense
            # samples there could pick a segment's integrated end instead, off by the residual)
            xs = np.array(guess.x_nodes[:-1], float) if same else guess.sample(nodes)
            z0 = np.asarray(guess.z, float)
        else:
            x0 = np.zeros(problem.n_x) if guess is None else np.asarray(guess, float).reshape(-1)
            xs, z0 = np.tile(x0, (self.segments, 1)), np.asarray(problem.z_guess, float)
        return np.concatenate([xs.reshape(-1), z0.reshape(-1)])

    def solve(self, problem: PeriodicProblem, guess=None, *, raise_on_failure: bool = True) -> PeriodicOrbit:
        w = self.initial_guess(problem, guess)
        start = time.perf_counter()
        r, qf = self._residual(problem, w)
        norm = np.max(np.abs(r)) if np.all(np.isfinite(r)) else np.inf
        it, n_jac, J, reuse = 0, 0, None, False
        while norm > self.tol and it < self.max_iter and np.isfinite(norm):
            fresh = J is None or not reuse
            if fresh:
                J, n_jac = self._jacobian(problem, w, qf), n_jac + 1
            step = np.linalg.solve(J, -r)
            # Near the tolerance (within 1e4 tol) J barely changes and the residual's
            # integration noise, not J, limits the progress: keep J there, line search included.
            near = norm <= 1e4 * self.tol
            lam = 1.0
            while True:
                r_new, qf_new = self._residual(problem, w + lam * step)
                n_new = np.max(np.abs(r_new)) if np.all(np.isfinite(r_new)) else np.inf
                decrease = n_new < (1 - 1e-4 * lam) * norm
                if decrease or lam < 1e-3 or not (fresh or near):
                    break
                lam *= 0.5
            if not (fresh or near or decrease):
                reuse = False  # a kept Jacobian failed far from the solution: form it here, retry
                continue
            # keep J (chord steps: residual evaluations only) while full steps contract fast
            reuse = (lam == 1.0 and n_new <= 0.1 * norm) or n_new <= 1e4 * self.tol
            w, r, qf, norm = w + lam * step, r_new, qf_new, n_new
            it += 1
        wall = time.perf_counter() - start
        ok = bool(np.isfinite(norm) and norm <= self.tol)
        stats = {"iterations": it, "jacobians": n_jac, "status": "converged" if ok else "not converged",
                 "wall_time_s": wall, "periodicity_residual": float(norm), "solver": "newton"}
        if not ok and raise_on_failure:
            raise ConvergenceError(f"shooting (K={self.segments}) did not converge: residual "
                                   f"{norm:.2e} after {it} Newton iterations", stats=stats)
        nx, K = problem.n_x, self.segments
        xs = w[:nx * K].reshape(K, nx)
        z = w[nx * K:]
        nodes = self.times(problem.period)
        t_dense, x_dense = self._dense(problem, xs, z)
        # the averages of the last residual evaluation: those the closure equations were solved with
        avg = qf.sum(axis=1) / problem.period if problem.n_h else np.zeros(0)
        return PeriodicOrbit(t_nodes=nodes, x_nodes=np.vstack([xs, xs[:1]]), t_dense=t_dense,
                             x_dense=x_dense, z=z, averages=avg, p=np.asarray(problem.p, float),
                             period=problem.period, method=self, converged=ok, stats=stats)

    def _sampled(self, problem, xs, z, samples: int):
        """States at `samples` equal steps through each segment, integrated from the segment
        starts xs (K, n_x) in one mapped call: array (K, samples, n_x)."""
        K, nx = self.segments, problem.n_x

        def build():
            F = self._integrator(problem, problem.period / K, samples)
            x0, pz = ca.MX.sym("x0", nx), ca.MX.sym("pz", F.size1_in(F.index_in("p")))
            return ca.Function("sampled", [x0, pz], [F(x0=x0, p=pz)["xf"]]).map(K)
        fm = SOLVERS.get(problem.rhs, ("sampled", problem.outputs, problem.period, samples, self), build)
        t0 = np.arange(K) * problem.period / K
        pz = np.vstack([np.tile(np.concatenate([z, problem.p])[:, None], (1, K)), t0[None, :]])
        out = np.asarray(fm(np.asarray(xs).T, pz))  # (nx, K * samples)
        return out.reshape(nx, K, samples).transpose(1, 2, 0)

    def _dense(self, problem, xs, z):
        """Samples of the solved orbit, `samples` per segment, for interpolation."""
        K = self.segments
        sub = np.linspace(0.0, problem.period / K, self.samples + 1)[1:]
        t0 = problem.period * np.arange(K) / K
        ts = np.concatenate([t0, (t0[:, None] + sub[None, :]).reshape(-1)])
        xsd = np.vstack([xs, self._sampled(problem, xs, z, self.samples).reshape(-1, problem.n_x)])
        return ts, xsd

    def transition_factors(self, problem: PeriodicProblem, orbit: PeriodicOrbit):
        """Factors d x(t_{j+1}) / d x(t_j) on K * floquet_substeps sub-intervals, each from the
        variational equations started on the solved orbit."""
        m = self.segments * self.floquet_substeps
        h = problem.period / m
        nx = problem.n_x
        V = self._variational(problem, h, False)

        def build():
            x0 = ca.MX.sym("x0", nx)
            pz = ca.MX.sym("pz", V.size1_in(V.index_in("p")))
            xf = V(x0=ca.vertcat(x0, ca.vec(ca.DM.eye(nx))), p=pz)["xf"]
            return ca.Function("seg_jac", [x0, pz], [ca.reshape(xf[nx:], nx, nx)]).map(m)
        jac = SOLVERS.get(V, ("jac", m), build)
        t = np.arange(m + 1) * h
        starts = self._states_at(problem, orbit)
        pz = np.vstack([np.tile(np.concatenate([orbit.z, orbit.p])[:, None], (1, m)), t[None, :-1]])
        J = np.asarray(jac(starts.T, pz))
        return t, [J[:, j * nx:(j + 1) * nx] for j in range(m)]

    def _states_at(self, problem, orbit):
        """States on the solved orbit at the sub-interval starts, integrated (not interpolated)
        from the segment nodes so the factors are linearisations about the true orbit."""
        K, sub, nx = self.segments, self.floquet_substeps, problem.n_x
        xs = orbit.x_nodes[:K]
        if sub == 1:
            return np.array(xs)
        inner = self._sampled(problem, xs, orbit.z, sub)[:, :-1, :]  # (K, sub - 1, nx)
        return np.concatenate([xs[:, None, :], inner], axis=1).reshape(-1, nx)


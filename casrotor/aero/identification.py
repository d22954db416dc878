"""Identification of dynamic-stall coefficients from measured loops: one periodic optimal-control NLP.

The theory is a parameter (casrotor.aero.fit_theories: ``onera``, casrotor.aero.onera, or
``beddoes-leishman``, casrotor.aero.beddoes_leishman); the text below is written for ONERA, the
first family, and holds for both with the family's states, parameters and constraints.

Each measured frame (alpha = mean + amp sin(k tau), Mach M) is a periodic orbit of the section
model under the prescribed pitch motion of casrotor.aero.oscillation
(tau = V t / b, period T = 2 pi / k). All frames are posed together as ONE nonlinear program
(docs/theory/dynamic_stall_fit.md):

    min_{p, X_1..X_F}  sum_f sum_c  W_c / n_fc  sum_m (c_model(X_f, tau_m) - c_m)^2
                       + mu sum_j ((p_j - p_lit,j) / s_j)^2
    s.t.  Radau IIA collocation of y' = f(y, tau; p) on N_f uniform intervals of [0, T_f],
          x(T_f) = x(0) for every frame (periodicity),   p_lo <= p <= p_hi

- p: the free ONERA coefficients (polynomial laws in dCz^2 of onera.py: lift a, sqrt(r), e;
  drag a_d, r_d, E_d; moment a_m, r_m, E_m; optionally lambda and delta/a), bounded so every
  stalled mode stays damped (c0 > 0, c1 >= 0 for damping and frequency laws, as the loader).
- X_f: the 7 ONERA states at the d = 3 Radau points of every interval. The start of interval
  i is the last Radau point of interval i - 1 and the start of interval 0 is the last point of
  interval N - 1: the periodicity constraint x(T) = x(0) is imposed by this identification
  (eliminated exactly, so there is no redundant equality for IPOPT's constraint qualification).
- Data: every digitised point keeps the stroke given by its digitisation order
  (oscillation.digitised_upstroke); its phase on that stroke is phi = asin(s) (upstroke) or
  pi - asin(s) (downstroke), s = (alpha - mean) / amp clipped to [-1, 1], and the model is the
  collocation polynomial of the states at tau = phi / k, pushed through the exact load
  expressions (cl, cd, cm of oscillation.coefficients). This is "interpolated at the measured
  alpha on its own stroke", the convention of oscillation.loop_errors.
- W_c: weights per coefficient (default cl 1, cd 1, cm 4: the cm loop spans about half the
  range of cl and cd in deep stall, so its errors count in units of about half theirs); n_fc:
  the number of points, so each frame and coefficient counts by its mean square, not its
  number of digitised points. mu: weak pull toward the literature set (default 1e-4), s_j =
  max(|p_lit,j|, 0.1).

Derivatives are exact (CasADi AD of the spline-based right-hand side, exact Hessian in
IPOPT). For fixed p the ONERA states enter the equations linearly, so the collocation system
is linear in X: the initial guess (and solve_states) is one sparse solve; for Beddoes-Leishman
it is block-triangular (fit_theories), and solve_states is a Newton loop on the same sparse
Jacobian (two to three steps). The reduced objective J(p) and its adjoint gradient are
available for checks and standard errors.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import casadi as ca
import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from casrotor.errors import InputError
from casrotor.aero.fit_data import (COUPLINGS, DAMPING_PAIRS, DEFAULT_FREE, DEFAULT_PRIOR, DEFAULT_WEIGHTS, DEGREE,
                                    LINEAR_LAWS_FREE, PARAMETERS, ZETA_MIN, FrameData, coefficients_toml,
                                    get_parameter, stroke_phase, with_parameters)
from casrotor.aero.fit_theories import FAMILIES, family as fit_family
from casrotor.aero.oscillation import COEFFICIENTS, coefficients, kinematics, table_linear_coefficients
from casrotor.aero.quasisteady import StallDeficits, smooth_airfoil

# The frame data, parameter table and coefficient file live in casrotor.aero.fit_data; they are
# re-exported so ``casrotor.aero.identification`` stays the one import of the fit.
__all__ = ["COUPLINGS", "DAMPING_PAIRS", "DEFAULT_FREE", "DEFAULT_PRIOR", "DEFAULT_WEIGHTS", "DEGREE", "FAMILIES",
           "FitProblem", "FitResult", "FrameData", "LINEAR_LAWS_FREE", "PARAMETERS", "ZETA_MIN", "coefficients_toml",
           "get_parameter", "identify", "stroke_phase", "with_parameters"]


# --- the NLP ---------------------------------------------------------------------------------------

def _radau(d=DEGREE):
    """Nodes [0, tau_1..tau_d], derivative matrix C[r, j] = L_r'(tau_j) (j = 1..d) and the
    Lagrange basis as a function of s in [0, 1]."""
    nodes = np.array([0.0] + list(ca.collocation_points(d, "radau")))
    polys = []
    for r in range(d + 1):
        p = np.poly1d([1.0])
        for q in range(d + 1):
            if q != r:
                p = p * np.poly1d([1.0, -nodes[q]]) / (nodes[r] - nodes[q])
        polys.append(p)
    cmat = np.array([[polys[r].deriv()(nodes[j]) for j in range(1, d + 1)] for r in range(d + 1)])
    return nodes, cmat, polys


@dataclass
class _FrameBlock:
    data: FrameData
    n_intervals: int
    taus: np.ndarray           # collocation times (N d)
    dmat: sp.csc_matrix        # (N d) x (N d): X @ dmat = h x' at the collocation points
    h: float
    interp: sp.csc_matrix      # (N d) x n_meas: X @ interp = states at the measurement times
    tau_meas: np.ndarray
    select: np.ndarray         # 3 x n_meas one-hot
    values: np.ndarray
    sqrt_w: np.ndarray         # sqrt(W_c / n_fc) per measurement
    coef_of: list              # coefficient name per measurement
    f_fun: ca.Function         # (y, tau, p) -> y'
    g_fun: ca.Function         # (y, tau, p) -> (cl, cd, cm)


class FitProblem:
    """The NLP of the module docstring, built once; identify() solves it."""

    def __init__(self, frames, base="naca0012", free=None, airfoil="naca0012",
                 weights=None, prior_weight=DEFAULT_PRIOR, max_step=1.0, min_intervals=48,
                 prior=None, theory="onera"):
        """frames: FrameData list; theory: a name in fit_theories.FAMILIES (or a family object);
        base: literature coefficients of that theory (or file/name) giving the fixed parameters,
        the start and the prior; free: parameter names (default: the family's default_free);
        max_step: largest collocation interval [tau units, semichords travelled];
        prior: {name: value} overriding the pull targets (default: the base values)."""
        self.family = fit_family(theory)
        self.base = self.family.load(base)
        self.free = tuple(self.family.default_free if free is None else free)
        if not self.free:
            raise InputError("identification: no free parameter")
        bounds = [self.family.bounds(n) for n in self.free]
        self.n_states = self.family.n_states(self.base, self.free)
        self.frames = list(frames)
        if not self.frames:
            raise InputError("identification: no frames given")
        self.airfoil = airfoil
        self.weights = dict(DEFAULT_WEIGHTS, **(weights or {}))
        self.prior_weight = float(prior_weight)
        self.p0 = np.array([self.family.get(self.base, n) for n in self.free])
        prior = prior or {}
        self.p_prior = np.array([prior.get(n, v) for n, v in zip(self.free, self.p0)])
        self.p_scale = np.maximum(np.abs(self.p_prior), 0.1)
        self.lbp = np.array([lo for lo, _ in bounds])
        self.ubp = np.array([hi for _, hi in bounds])
        self.p0 = np.clip(self.p0, self.lbp, self.ubp)
        self.nodes, self.cmat, self.polys = _radau()
        self.blocks = [self._block(f, max_step, min_intervals) for f in self.frames]
        self._build()

    # one frame's constant matrices and functions
    def _block(self, fd: FrameData, max_step, min_intervals):
        d = DEGREE
        osc = fd.oscillation
        period = osc.period
        n = max(int(min_intervals), int(math.ceil(period / max_step)))
        h = period / n
        taus = np.array([(i + self.nodes[j]) * h for i in range(n) for j in range(1, d + 1)])
        nd = n * d
        rows, cols, vals = [], [], []
        for i in range(n):
            start = (i * d - 1) % nd
            for j in range(1, d + 1):
                col = i * d + j - 1
                for r in range(d + 1):
                    rows.append(start if r == 0 else i * d + r - 1)
                    cols.append(col)
                    vals.append(self.cmat[r, j - 1])
        dmat = sp.csc_matrix((vals, (rows, cols)), shape=(nd, nd))
        # measurements
        t_list, sel, val, wts, names = [], [], [], [], []
        for c in COEFFICIENTS:
            if c not in fd.points or self.weights.get(c, 0.0) <= 0:
                continue
            a, v, up = (np.asarray(x) for x in fd.points[c])
            if a.size == 0:
                continue
            t_list.append(stroke_phase(a, up, fd.mean_deg, fd.amplitude_deg) / fd.k)
            sel += [COEFFICIENTS.index(c)] * a.size
            val.append(v)
            wts.append(np.full(a.size, math.sqrt(self.weights[c] / a.size)))
            names += [c] * a.size
        if not t_list:
            raise InputError(f"identification: frame {fd.label} has no points with a positive weight")
        tau_m = np.concatenate(t_list)
        m = tau_m.size
        rows, cols, vals = [], [], []
        for q, t in enumerate(tau_m):
            i = min(int(t / h), n - 1)
            s = t / h - i
            for r in range(d + 1):
                rows.append((i * d - 1) % nd if r == 0 else i * d + r - 1)
                cols.append(q)
                vals.append(self.polys[r](s))
        interp = sp.csc_matrix((vals, (rows, cols)), shape=(nd, m))
        select = np.zeros((3, m))
        select[np.array(sel), np.arange(m)] = 1.0
        # model functions of this frame (its Mach number through Prandtl-Glauert, as airfoil-loop)
        af = smooth_airfoil(self.airfoil).with_mach(fd.mach)
        deficits = StallDeficits.build(af, table_linear_coefficients(af))
        p = ca.SX.sym("p", len(self.free))
        theory = self.family.theory(self.family.with_values(self.base, self.free, ca.vertsplit(p)), deficits)
        y, tau = ca.SX.sym("y", self.n_states), ca.SX.sym("tau")
        kin = kinematics(tau, osc)
        tag = "frame" + "".join(ch if ch.isalnum() else "x" for ch in fd.label)
        f_fun = ca.Function(f"f_{tag}", [y, tau, p], [theory.state_derivative(y, kin)])
        g_fun = ca.Function(f"g_{tag}", [y, tau, p],
                            [ca.vertcat(*coefficients(kin, *theory.circulations(y, kin)))])
        return _FrameBlock(fd, n, taus, dmat, h, interp, tau_m, select, np.concatenate(val),
                           np.concatenate(wts), names, f_fun, g_fun)

    def _build(self):
        npar = len(self.free)
        p = ca.MX.sym("p", npar)
        xs, gs, res = [], [], []
        self.state_slices = []
        offset = npar
        for b in self.blocks:
            nd = b.n_intervals * DEGREE
            x = ca.MX.sym(f"X{len(xs)}", self.n_states, nd)
            xs.append(ca.vec(x))
            self.state_slices.append(slice(offset, offset + self.n_states * nd))
            offset += self.n_states * nd
            fx = b.f_fun.map(nd)(x, ca.DM(b.taus).T, p)
            gs.append(ca.vec(ca.mtimes(x, ca.DM(b.dmat)) - b.h * fx))
            ym = ca.mtimes(x, ca.DM(b.interp))
            model = ca.sum1(b.g_fun.map(b.tau_meas.size)(ym, ca.DM(b.tau_meas).T, p) * ca.DM(b.select))
            res.append(((model - ca.DM(b.values).T) * ca.DM(b.sqrt_w).T).T)
        self.n_x = offset
        w = ca.vertcat(p, *xs)
        r = ca.vertcat(*res)
        prior = math.sqrt(self.prior_weight) * (p - ca.DM(self.p_prior)) / ca.DM(self.p_scale)
        self.w = w
        self.residual_fun = ca.Function("residuals", [w], [r])
        obj = ca.sumsqr(r) + ca.sumsqr(prior)
        g = ca.vertcat(*gs)
        # the family's inequalities (ONERA: no ringing of DAMPING_PAIRS; B-L: A1 + A2 < 1), >= 0
        ineq = self.family.inequalities({n: p[i] for i, n in enumerate(self.free)}, self.base)
        self.n_ineq = len(ineq)
        self.nlp = {"x": w, "f": obj, "g": ca.vertcat(g, *ineq)}
        self.f_fun = ca.Function("f", [w], [obj])
        self.grad_fun = ca.Function("grad_f", [w], [ca.gradient(obj, w)])
        self.g_fun = ca.Function("g", [w], [g])
        self.jac_g_fun = ca.Function("jac_g", [w], [ca.jacobian(g, w)])
        self.jac_r_fun = ca.Function("jac_r", [w], [ca.jacobian(r, w)])

    # --- helpers on the full vector --------------------------------------------------------
    def pack(self, p, states=None):
        w = np.zeros(self.n_x)
        w[:len(self.free)] = p
        if states is not None:
            for sl, x in zip(self.state_slices, states):
                w[sl] = np.asarray(x).ravel(order="F")
        return w

    def states_of(self, w):
        return [np.asarray(w[sl]).reshape((self.n_states, -1), order="F") for sl in self.state_slices]

    def solve_states(self, p, tol=1e-11, max_newton=12, start=None):
        """Full vector with the periodic collocation states for parameters p, plus the factorised
        state Jacobian at them. Newton on the collocation equations from zero states: one step is
        exact when the states enter linearly (ONERA); B-L's block-triangular system takes two or
        three. tol: max |g| [state units per interval]; far below the collocation error (~1e-4).
        start: a full vector whose states start Newton (default: the family's start_state)."""
        w = self.pack(p)
        if start is not None:
            w[len(self.free):] = np.asarray(start, float)[len(self.free):]
        else:
            x0 = self.family.start_state(self.n_states)
            for sl in self.state_slices:
                w[sl] = np.tile(x0, (sl.stop - sl.start) // self.n_states)
        npar = len(self.free)
        for _ in range(max_newton):
            jac = _to_scipy(self.jac_g_fun(w))
            lu = spla.splu(jac[:, npar:].tocsc())
            w[npar:] -= lu.solve(np.array(self.g_fun(w)).ravel())
            if self.family.linear_in_states:
                break
            if np.max(np.abs(np.array(self.g_fun(w)).ravel())) < tol:
                break
        else:
            from casrotor.errors import ConvergenceError
            raise ConvergenceError(f"identification: periodic states not found for p = {p} "
                                   f"(Newton, {max_newton} steps)")
        jac = _to_scipy(self.jac_g_fun(w))
        # the state Jacobian and d g / d p at the solution (products p x X change with X)
        return w, spla.splu(jac[:, npar:].tocsc()), jac

    def reduced_objective(self, p):
        """J(p) = objective at the periodic states of p (the NLP with the constraints eliminated)."""
        w, _, _ = self.solve_states(p)
        return float(self.f_fun(w))

    def reduced_gradient(self, p):
        """dJ/dp by the adjoint of the collocation equations: f_p - lam^T g_p, Jx^T lam = f_x."""
        w, lu, jac = self.solve_states(p)
        npar = len(self.free)
        gf = np.array(self.grad_fun(w)).ravel()
        lam = lu.solve(gf[npar:], trans="T")
        return gf[:npar] - jac[:, :npar].T @ lam

    def sensitivity(self, w, lu, jac):
        """d r / d p along the periodic states (for Gauss-Newton standard errors)."""
        npar = len(self.free)
        jr = _to_scipy(self.jac_r_fun(w))
        dx = -lu.solve(jac[:, :npar].toarray())
        return jr[:, :npar].toarray() + jr[:, npar:] @ dx

    def frame_errors(self, w):
        """{label: {c: (rms, max abs)}} of model minus data at the measured points."""
        out = {}
        r = np.array(self.residual_fun(w)).ravel()
        k = 0
        for b in self.blocks:
            m = b.values.size
            e = r[k:k + m] / b.sqrt_w
            k += m
            names = np.array(b.coef_of)
            out[b.data.label] = {c: (float(np.sqrt(np.mean(e[names == c] ** 2))),
                                     float(np.max(np.abs(e[names == c]))))
                                 for c in COEFFICIENTS if np.any(names == c)}
        return out


def _to_scipy(m):
    """CasADi DM (sparse) -> scipy csc."""
    m = ca.DM(m)
    r, c = m.sparsity().get_triplet()
    return sp.csc_matrix((np.array(m.nonzeros()), (r, c)), shape=m.shape)


@dataclass
class FitResult:
    """Identified coefficients and the fit's provenance."""

    coefficients: object        # the family's coefficient object (OneraCoefficients, ...)
    names: tuple
    values: np.ndarray
    start: np.ndarray
    prior: np.ndarray
    std_errors: np.ndarray
    objective: float
    status: str
    iterations: int
    seconds: float
    errors: dict            # per frame, per coefficient: (rms, max)
    start_errors: dict
    problem: FitProblem = None

    def summary(self):
        lines = [f"IPOPT: {self.status}, {self.iterations} iterations, {self.seconds:.1f} s, "
                 f"objective {self.objective:.5g}"]
        for n, v, v0, s in zip(self.names, self.values, self.start, self.std_errors):
            lines.append(f"  {n:24s} {v:+.4f}  (start {v0:+.4f}, std err {s:.2g})")
        for f, e in self.errors.items():
            e0 = self.start_errors[f]
            lines.append(f"  frame {f}: " + ", ".join(
                f"{c} rms {e[c][0]:.3f} (start {e0[c][0]:.3f})" for c in e))
        return "\n".join(lines)


def identify(problem: FitProblem, verbose=False, max_iter=300, tol=1e-8) -> FitResult:
    """Solve the NLP with IPOPT (exact Hessian). The start: literature parameters with their
    periodic states (one linear solve). Raises ConvergenceError if IPOPT fails."""
    from casrotor.errors import ConvergenceError
    t0 = time.perf_counter()
    w0, _, _ = problem.solve_states(problem.p0)
    start_errors = problem.frame_errors(w0)
    npar = len(problem.free)
    lbx = np.full(problem.n_x, -np.inf)
    ubx = np.full(problem.n_x, np.inf)
    lbx[:npar], ubx[:npar] = problem.lbp, problem.ubp
    opts = {"ipopt.print_level": 5 if verbose else 0, "print_time": False,
            "ipopt.max_iter": int(max_iter), "ipopt.tol": tol, "ipopt.sb": "yes", "expand": True}
    solver = ca.nlpsol("dynamic_stall_fit", "ipopt", problem.nlp, opts)
    n_eq = problem.nlp["g"].shape[0] - problem.n_ineq
    lbg = np.concatenate([np.zeros(n_eq), np.zeros(problem.n_ineq)])
    ubg = np.concatenate([np.zeros(n_eq), np.full(problem.n_ineq, np.inf)])
    sol = solver(x0=w0, lbx=lbx, ubx=ubx, lbg=lbg, ubg=ubg)
    stats = solver.stats()
    status = stats.get("return_status", "?")
    if not stats.get("success", False) and status not in ("Solved_To_Acceptable_Level",):
        raise ConvergenceError(f"airfoil-fit: IPOPT did not converge ({status})", stats=stats)
    # IPOPT may leave a bound violated by its tolerance (1e-8): clip onto the box, so the file
    # passes the loader's sign checks (the states are re-solved at the clipped point)
    p_hat = np.clip(np.array(sol["x"]).ravel()[:npar], problem.lbp, problem.ubp)
    # re-solve the states exactly (same NLP point), Newton from IPOPT's states
    w, lu, jac = problem.solve_states(p_hat, start=np.array(sol["x"]).ravel())
    seconds = time.perf_counter() - t0
    # Gauss-Newton standard errors: sigma^2 (S^T S)^-1 with sigma^2 = rss / (m - n)
    r = np.array(problem.residual_fun(w)).ravel()
    sens = problem.sensitivity(w, lu, jac)
    m = r.size
    sigma2 = float(r @ r) / max(m - npar, 1)
    std = np.full(npar, np.inf)          # inf: not identifiable from these frames
    live = np.linalg.norm(sens, axis=0) > 1e-12
    try:
        cov = sigma2 * np.linalg.inv(sens[:, live].T @ sens[:, live])
        std[live] = np.sqrt(np.maximum(np.diag(cov), 0.0))
    except np.linalg.LinAlgError:
        pass
    coeffs = problem.family.with_values(problem.base, problem.free, [float(v) for v in p_hat])
    return FitResult(coeffs, problem.free, p_hat, problem.p0.copy(), problem.p_prior.copy(), std,
                     float(sol["f"]), status, int(stats.get("iter_count", -1)), seconds,
                     problem.frame_errors(w), start_errors, problem)

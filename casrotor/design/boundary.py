"""Stability boundaries: the parameter value at which a mode's damping reaches a margin.

    b = stability_boundary(rotor, op, "theta0", margin=0.0, blade=BladeSpec("rigid-flap-lag"))
    b.value                      # collective [rad] at which the lag damping is zero at op's mu
    curve = boundary_curve(rotor, op, "theta0", over="mu", values=[0.1, 0.2, 0.3])

Newton's method on sigma(v) - margin = 0 with the exact derivative d sigma / dv of
casrotor.design.sensitivity: each iteration is one warm-started collocation solve plus one
sensitivity, and converges quadratically. ``bisect_boundary`` finds the same value by bisection
on direct solves (no derivatives), as the independent check. Boundary curves over a second
parameter s follow by continuation: the tangent dv/ds = -sigma_s / sigma_v at the last boundary
point (both from one sensitivity) predicts the next, Newton corrects it, and a failed step is
halved. Any parameter of the point works (casrotor.design.setup.point_setup: operating
parameters, the thrust target "ct" of a trimmed point, rotor constants); values are in the
parameter's own unit (radians for angles).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from functools import partial

import numpy as np

from casrotor import limits
from casrotor.blade.defaults import default_collocation
from casrotor.blade.spec import BladeSpec
from casrotor.errors import CasrotorError, ConvergenceError, InputError
from casrotor.floquet.analysis import floquet_modes
from casrotor.periodic.collocation import Collocation
from casrotor.design.sensitivity import periodic_sensitivity
from casrotor.design.setup import PointSetup, point_setup


@dataclass(frozen=True)
class BoundaryPoint:
    """One boundary point. value: the parameter there; damping_per_s: the mode's damping
    (= margin to the tolerance); slope: d damping / d value [1/s per unit]; other: {name: value}
    of the continuation parameter (if any); d_other: d damping / d other; history: the Newton
    (value, damping) iterates; sensitivity: the casrotor.design.sensitivity.Sensitivity at the point."""

    parameter: str
    value: float
    margin: float
    mode: str
    damping_per_s: float
    frequency_per_rev: float
    slope: float
    iterations: int
    history: tuple
    converged: bool
    wall_time_s: float
    other: dict = field(default_factory=dict)
    d_other: dict = field(default_factory=dict)
    sensitivity: object = None
    orbit: object = None

    def as_dict(self) -> dict:
        return {"parameter": self.parameter, "value": self.value, "margin_per_s": self.margin, "mode": self.mode,
                "damping_per_s": self.damping_per_s, "frequency_per_rev": self.frequency_per_rev,
                "slope_per_s_per_unit": self.slope, "iterations": self.iterations,
                "history": [list(h) for h in self.history], "converged": self.converged,
                "wall_time_s": self.wall_time_s, "other": dict(self.other),
                "d_damping_d_other": dict(self.d_other)}


def _evaluate(setup: PointSetup, method: Collocation, p, guess, names, mode):
    """Solve at parameters p and differentiate the mode's damping w.r.t. ``names``."""
    problem = setup.problem.with_parameters(p)
    orbit = method.solve(problem, guess)
    idx = [setup.index(n) for n in names]
    scale = [1.0 / setup.factors.get(n, 1.0) for n in names]
    sens = periodic_sensitivity(problem, orbit, method, parameters=idx, names=setup.names, scale=scale,
                                floquet_options=setup.floquet_options())
    return sens, _mode(sens, mode)


def _mode(result, label):
    try:
        return result.mode(label)
    except KeyError:
        raise InputError(f"boundary: no mode labelled {label!r}; labels: "
                         f"{', '.join(m.label for m in result.modes)}") from None


def _newton(setup, method, p, param, margin, mode, guess, *, tol, max_iter, max_step, also=()):
    start = time.perf_counter()
    i = setup.index(param)
    f = setup.factors.get(param, 1.0)
    names = (param,) + tuple(n for n in also if n != param)
    history = []
    p = np.array(p, float)
    converged = False
    for it in range(1, max_iter + 1):
        sens, m = _evaluate(setup, method, p, guess, names, mode)
        guess = sens.orbit
        value = setup.value(param, p)
        history.append((value, m.damping_per_s))
        slope = m.d_damping[param]
        err = m.damping_per_s - margin
        if abs(err) <= tol:
            converged = True
            break
        errs = [abs(dmp - margin) for _, dmp in history]
        if sum(1 for a, b in zip(errs, errs[1:]) if b > 0.9 * a) >= 2:
            break   # no steady decrease (no root nearby, or a fold): give up early
        if slope == 0.0 or not math.isfinite(slope):
            raise ConvergenceError(f"boundary: d damping / d {param} vanished at {param} = {value:.6g}")
        step = -err / slope
        if max_step is not None and abs(step) > max_step:
            step = math.copysign(max_step, step)
        p[i] += step / f
    wall = time.perf_counter() - start
    if not converged:
        raise ConvergenceError(f"boundary: Newton on {param} did not reach the margin within {max_iter} "
                               f"iterations (last {param} = {history[-1][0]:.6g}, damping {history[-1][1]:.3e} 1/s)")
    return BoundaryPoint(parameter=param, value=setup.value(param, p), margin=margin, mode=mode,
                         damping_per_s=m.damping_per_s, frequency_per_rev=m.frequency_per_rev, slope=slope,
                         iterations=len(history), history=tuple(history), converged=converged, wall_time_s=wall,
                         d_other={n: m.d_damping[n] for n in names[1:]}, sensitivity=sens,
                         orbit=sens.orbit), p



def check_parameter_values(name: str, values, label: str) -> None:
    """InputError unless every value of parameter ``name`` (its library unit: radians for
    angles) lies in the range casrotor.limits gives it (in the command-line unit, degrees for
    angles). Parameters without a range (rotor constants, ct) pass. The library's own guard,
    so that a boundary is never searched where the models do not hold (e.g. mu = 1.5)."""
    rng = limits.RANGES.get(name)
    if rng is None:
        return
    for v in values:
        limits.check(name, math.degrees(v) if rng.unit == "deg" else float(v), label=label)


def inside_ranges(name: str, value: float, bounds: dict | None = None) -> bool:
    """Whether ``value`` of ``name`` (library unit, radians for angles) lies in its
    casrotor.limits range and in ``bounds`` {name: (lo, hi)} (library units) where given."""
    rng = limits.RANGES.get(name)
    if rng is not None and not rng.contains(math.degrees(value) if rng.unit == "deg" else float(value)):
        return False
    lo, hi = (bounds or {}).get(name, (-math.inf, math.inf))
    return bool(lo <= value <= hi)


def stability_boundary(rotor, op, param: str = "theta0", margin: float = 0.0, blade: BladeSpec = BladeSpec(),
                       method: Collocation | None = None, trim=None, start: float | None = None,
                       mode: str = "lag-1", tol: float = 1e-9, max_iter: int = 15, max_step: float | None = None,
                       guess=None) -> BoundaryPoint:
    """The value of ``param`` at which the damping of ``mode`` equals ``margin`` [1/s], by Newton
    from ``start`` (default: the value at ``op``), all other parameters as at ``op`` (and trim).
    tol: on the damping [1/s]. max_step: largest Newton step in the parameter's unit."""
    method = default_collocation(blade.aero) if method is None else method
    if not isinstance(method, Collocation):
        raise InputError("boundary: Newton uses the exact collocation sensitivities; choose the collocation method")
    setup = point_setup(rotor, op, (param,), blade, trim)
    setup.index(param)
    p = setup.with_value(param, start).p if start is not None else np.array(setup.problem.p, float)
    if setup.freed is not None:
        guess = setup.freed.extend_guess(guess)
    point, _ = _newton(setup, method, p, param, margin, mode, guess, tol=tol, max_iter=max_iter, max_step=max_step)
    return point


def mode_damping(setup: PointSetup, method, p, guess=None, mode: str = "lag-1"):
    """Direct solve (no derivatives): (damping, frequency, orbit) of ``mode`` at parameters p."""
    problem = setup.problem.with_parameters(p)
    orbit = method.solve(problem, guess)
    times, factors = orbit.method.transition_factors(problem, orbit)
    m = _mode(floquet_modes(times, factors, **setup.floquet_options()), mode)
    return m.damping_per_s, m.frequency_per_rev, orbit


def bisect_boundary(rotor, op, param: str, lo: float, hi: float, margin: float = 0.0,
                    blade: BladeSpec = BladeSpec(), method=None, trim=None,
                    mode: str = "lag-1", xtol: float = 1e-7) -> dict:
    """Bisection for the boundary on direct solves (the check of the Newton boundary): the
    damping minus margin must change sign between lo and hi. Returns value, bracket, number
    of solves and wall time."""
    check_parameter_values(param, (lo, hi), f"bisection bracket of {param}")
    method = default_collocation(blade.aero) if method is None else method
    start = time.perf_counter()
    setup = point_setup(rotor, op, (param,), blade, trim)
    guess = None
    cache = {}

    def f(v):
        nonlocal guess
        d, _, orbit = mode_damping(setup, method, setup.with_value(param, v).p, guess, mode)
        guess = orbit
        cache[v] = d
        return d - margin

    fa, fb = f(lo), f(hi)
    if fa * fb > 0:
        raise InputError(f"bisection: the damping does not cross the margin between {param} = {lo:g} and {hi:g} "
                         f"({fa + margin:.4g} and {fb + margin:.4g} 1/s)")
    a, b = lo, hi
    while abs(b - a) > xtol:
        c = 0.5 * (a + b)
        fc = f(c)
        if fc == 0.0:
            a = b = c
            break
        if (fc < 0) == (fa < 0):
            a, fa = c, fc
        else:
            b, fb = c, fc
    return {"parameter": param, "value": 0.5 * (a + b), "bracket": (a, b), "solves": len(cache),
            "wall_time_s": time.perf_counter() - start}


def boundary_curve(rotor, op, param: str, over: str, values, margin: float = 0.0, blade: BladeSpec = BladeSpec(),
                   method: Collocation | None = None, trim=None, start: float | None = None,
                   mode: str = "lag-1", tol: float = 1e-9, max_iter: int = 10, max_halvings: int = 3,
                   progress=None) -> list:
    """Boundary values of ``param`` along ``values`` of a second parameter ``over``, by
    continuation with a tangent predictor. Points that cannot be reached (no convergence after
    ``max_halvings`` step halvings) end the curve; the points found so far are returned."""
    method = default_collocation(blade.aero) if method is None else method
    if not isinstance(method, Collocation):
        raise InputError("boundary: Newton uses the exact collocation sensitivities; choose the collocation method")
    if over == param:
        raise InputError("boundary curve: the continuation parameter must differ from the boundary parameter")
    check_parameter_values(over, values, f"boundary curve value of {over}")
    if start is not None:
        check_parameter_values(param, (start,), f"start of {param}")
    setup = point_setup(rotor, op, (param, over), blade, trim)
    io, ip = setup.index(over), setup.index(param)
    fo, fp = setup.factors.get(over, 1.0), setup.factors.get(param, 1.0)
    values = [float(v) for v in values]
    p = np.array(setup.problem.p, float)
    p[io] = (values[0] - setup.offsets.get(over, 0.0)) / fo
    if start is not None:
        p[ip] = (start - setup.offsets.get(param, 0.0)) / fp
    guess = setup.freed.extend_guess(None) if setup.freed is not None else None
    points = []
    try:
        point, p = _newton(setup, method, p, param, margin, mode, guess, tol=tol, max_iter=max_iter,
                           max_step=None, also=(over,))
    except (CasrotorError, np.linalg.LinAlgError, RuntimeError):
        return points
    point = _with_other(point, over, values[0])
    points.append(point)
    if progress is not None:
        progress(point)
    for target in values[1:]:
        s_cur = setup.value(over, p)
        step = target - s_cur
        halvings = 0
        while abs(target - s_cur) > 1e-12 * max(1.0, abs(target)):
            s_try = target if abs(step) >= abs(target - s_cur) else s_cur + step
            trial = np.array(p, float)
            tangent = -point.d_other[over] / point.slope           # dv/ds on the boundary
            trial[io] = (s_try - setup.offsets.get(over, 0.0)) / fo
            trial[ip] += tangent * (s_try - s_cur) / fp
            try:
                new_point, new_p = _newton(setup, method, trial, param, margin, mode, point.orbit, tol=tol,
                                           max_iter=max_iter, max_step=None, also=(over,))
            except (CasrotorError, np.linalg.LinAlgError, RuntimeError):
                halvings += 1
                if halvings > max_halvings:
                    return points
                step *= 0.5
                continue
            point, p, s_cur = _with_other(new_point, over, s_try), new_p, s_try
        points.append(point)
        if progress is not None:
            progress(point)
    return points


def boundary_branch(rotor, op, param: str, over: str, margin: float = 0.0, blade: BladeSpec = BladeSpec(),
                    method: Collocation | None = None, trim=None, start: float | None = None,
                    step: float = 0.05, n_points: int = 10, direction: float = 1.0, scales=(1.0, 1.0),
                    bounds: dict | None = None, mode: str = "lag-1", tol: float = 1e-9, max_iter: int = 8,
                    max_halvings: int = 3, progress=None) -> list:
    """The boundary as a curve in the (``param``, ``over``) plane by pseudo-arclength
    continuation, which passes folds where the boundary turns back in ``over`` (natural
    continuation, boundary_curve, stops there). The first point is the boundary in ``param`` at
    op's value of ``over``; then ``n_points`` steps of arclength ``step`` in the scaled plane
    (param / scales[0], over / scales[1]), starting towards increasing ``over`` if direction > 0.
    Predictor along the tangent of the damping contour sigma = margin (from the two exact
    derivatives), corrector by Newton on [sigma - margin, tangent . (y - y_pred)] = 0.

    The branch stays in the box where the models hold: the casrotor.limits ranges of ``param``
    and ``over`` (e.g. mu in [0, 1], theta0 in [-20, 20] deg) intersected with ``bounds``
    {name: (lo, hi)} (library units, radians for angles; further names also end the branch).
    It ends at the last point inside (inside_ranges); a corrected point outside is dropped, and
    a first boundary point outside gives an empty list (no boundary where the models hold)."""
    method = default_collocation(blade.aero) if method is None else method
    if not isinstance(method, Collocation):
        raise InputError("boundary: Newton uses the exact collocation sensitivities; choose the collocation method")
    if start is not None:
        check_parameter_values(param, (start,), f"start of {param}")
    setup = point_setup(rotor, op, (param, over), blade, trim)
    names = tuple(dict.fromkeys((param, over) + tuple(bounds or ())))
    inside = partial(_in_box, setup, names, bounds)
    iv, is_ = setup.index(param), setup.index(over)
    fv, fs = setup.factors.get(param, 1.0), setup.factors.get(over, 1.0)
    sv, ss = (float(v) for v in scales)
    p = np.array(setup.problem.p, float)
    if start is not None:
        p[iv] = (start - setup.offsets.get(param, 0.0)) / fv
    guess = setup.freed.extend_guess(None) if setup.freed is not None else None
    point, p = _newton(setup, method, p, param, margin, mode, guess, tol=tol, max_iter=max_iter,
                       max_step=None, also=(over,))
    point = _with_other(point, over, setup.value(over, p))
    if not inside(p):
        return []
    points = [point]
    if progress is not None:
        progress(point)

    def scaled(pp):
        return np.array([setup.value(param, pp) / sv, setup.value(over, pp) / ss])

    def set_scaled(pp, y):
        q = np.array(pp, float)
        q[iv] = (y[0] * sv - setup.offsets.get(param, 0.0)) / fv
        q[is_] = (y[1] * ss - setup.offsets.get(over, 0.0)) / fs
        return q

    def tangent(pt, previous=None):
        g = np.array([pt.slope * sv, pt.d_other[over] * ss])
        t = np.array([-g[1], g[0]]) / np.linalg.norm(g)
        ref = previous if previous is not None else np.array([0.0, direction])
        return t if t @ ref >= 0 else -t

    t = tangent(point)
    for _ in range(n_points):
        h = step
        for _ in range(max_halvings + 1):
            y_pred = scaled(p) + h * t
            start_time = time.perf_counter()
            found = _corrector(setup, method, partial(set_scaled, p), y_pred, t, point.orbit, (param, over), mode,
                               margin, (sv, ss), tol, max_iter)
            if found is not None:
                break
            h *= 0.5
        if found is None:
            return points
        if not inside(set_scaled(p, found[0])):
            return points
        p = set_scaled(p, found[0])
        point = _arclength_point(setup, param, over, margin, mode, p, found, time.perf_counter() - start_time)
        points.append(point)
        if progress is not None:
            progress(point)
        t = tangent(point, t)
    return points


def _in_box(setup, names, bounds, p) -> bool:
    """Whether every parameter of ``names`` at parameters p is inside_ranges (with ``bounds``)."""
    return all(inside_ranges(n, setup.value(n, p), bounds) for n in names)


def _arclength_point(setup, param, over, margin, mode, p, found, wall) -> BoundaryPoint:
    """The BoundaryPoint of a converged corrector ``found`` = (y, sensitivity, mode, history)
    at parameters p, ``wall`` seconds after its predictor."""
    _, sens, m, history = found
    return BoundaryPoint(parameter=param, value=setup.value(param, p), margin=margin, mode=mode,
                         damping_per_s=m.damping_per_s, frequency_per_rev=m.frequency_per_rev,
                         slope=m.d_damping[param], iterations=len(history), history=tuple(history),
                         converged=True, wall_time_s=wall, other={over: setup.value(over, p)},
                         d_other={over: m.d_damping[over]}, sensitivity=sens, orbit=sens.orbit)


def _corrector(setup, method, to_p, y_pred, t, orbit, names, mode, margin, scales, tol, max_iter):
    """Pseudo-arclength corrector: Newton on [sigma - margin, t . (y - y_pred)] = 0 in the
    scaled plane y = (param / scales[0], over / scales[1]) from the predictor y_pred (``to_p``
    maps y to the problem's p). Returns (y, sensitivity, mode sensitivity, history) or None if
    it does not converge within max_iter or a solve fails."""
    (param, over), (sv, ss) = names, scales
    y = y_pred.copy()
    history = []
    try:
        for _ in range(max_iter):
            sens, m = _evaluate(setup, method, to_p(y), orbit, names, mode)
            orbit = sens.orbit
            history.append((y[0] * sv, m.damping_per_s))
            F = np.array([m.damping_per_s - margin, t @ (y - y_pred)])
            if abs(F[0]) <= tol and abs(F[1]) <= 1e-12:
                return y, sens, m, history
            J = np.array([[m.d_damping[param] * sv, m.d_damping[over] * ss], t])
            y = y - np.linalg.solve(J, F)
    except (CasrotorError, np.linalg.LinAlgError, RuntimeError):
        pass
    return None


def _with_other(point: BoundaryPoint, name: str, value: float) -> BoundaryPoint:
    from dataclasses import replace
    return replace(point, other={name: value})

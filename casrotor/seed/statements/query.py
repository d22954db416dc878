"""Accessors on the lag-damping curves that the seed statements' criteria use (CurveQuery),
the thresholds of "flat", "close" and "significant", and the outcomes other than a verdict.

Thresholds [1/s]: TREND_TOL (a change smaller than this over a range is "flat"), CLOSE (curves
"close", "marginal differences"), SIGNIFICANT ("significant", "appreciable", "severe",
"sharp").
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

TREND_TOL = 0.02
CLOSE = 0.03
SIGNIFICANT = 0.1
DATA_RANGE = {0.0: 0.40, 3.0: 0.35}  # the measured mu range of each collective (seed text)


# The two texts of window()'s NotComputed, read by casrotor.design.verdict_robustness to tell a
# model that leaves a window short (unconverged orbits, split lag pairs, tracking flags) from a
# mu grid that is short there.
SHORT_SOLUTION = "too few converged, unambiguous points"
SHORT_GRID = "the mu grid has"


class NotComputed(Exception):
    """A curve, or enough unambiguous points of it, that the statement needs is missing."""


class NeedsData(Exception):
    """The statement is about the measured points, and none ship."""


class Mechanism(Exception):
    """The statement names a physical cause: judging it would need an ablation."""


def verdict(ok, evidence):
    """("agrees" | "differs", evidence)."""
    return ("agrees" if ok else "differs"), evidence


class CurveQuery:
    """Accessors on lag-damping curves for the statement criteria; ``used`` records every
    curve a criterion looked at (for its mesh-check change and its exclusions)."""

    def __init__(self, curves):
        self.curves = curves
        self.used = []

    def c(self, analysis, aero, theta0):
        """The curve with its tracking-flagged points (mode switch, frequency jump, split pair)
        removed: where the lag mode is ambiguous, no statement is judged on it."""
        c = self.curves.get((analysis, aero, float(theta0)))
        if c is None:
            raise NotComputed(f"{analysis}/{aero}/theta0={theta0:g} not computed")
        self.used.append(c)
        ambiguous = c.flagged
        if c.partner is not None:
            ambiguous = ambiguous | np.isfinite(c.partner)
        return replace(c, damping=np.where(ambiguous, np.nan, c.damping))

    @staticmethod
    def window(c, lo, hi):
        """(mu, damping) of the finite points with lo <= mu <= hi; NotComputed unless at least
        two and 75 % of the window's points are there (and, with its own message, when the mu grid
        itself has fewer than two points in the window)."""
        m = (c.mu >= lo - 1e-9) & (c.mu <= hi + 1e-9)
        if m.sum() < 2:  # a coarse grid (the assumption study's), not the solution, is short here
            raise NotComputed(f"{c.analysis}/{c.aero}/theta0={c.theta0_deg:g}: {SHORT_GRID} {int(m.sum())} "
                              f"point(s) in mu {lo:g}..{hi:g}, the criterion needs two")
        ok = m & np.isfinite(c.damping)
        if ok.sum() < max(2, int(m.sum() * 0.75)):
            raise NotComputed(f"{c.analysis}/{c.aero}/theta0={c.theta0_deg:g}: {SHORT_SOLUTION} "
                              f"in mu {lo:g}..{hi:g}")
        return c.mu[ok], c.damping[ok]

    def span(self, c, lo, hi) -> str:
        x, _ = self.window(c, lo, hi)
        return f"{x[0]:g}..{x[-1]:g}"

    def change(self, c, lo, hi):
        """Least-squares slope times the range width: the trend's net change [1/s]."""
        x, y = self.window(c, lo, hi)
        return float(np.polyfit(x, y, 1)[0] * (x[-1] - x[0]))

    def trend(self, c, lo, hi):
        d = self.change(c, lo, hi)
        return "increasing" if d > TREND_TOL else "decreasing" if d < -TREND_TOL else "flat"

    def steady(self, c, lo, hi, sign):
        """Net change of ``sign`` beyond TREND_TOL with no step against it beyond TREND_TOL."""
        x, y = self.window(c, lo, hi)
        steps = np.diff(y) * sign
        return self.change(c, lo, hi) * sign > TREND_TOL and bool(np.all(steps > -TREND_TOL))

    def at(self, c, mu):
        """Damping [1/s] at ``mu``, linear between neighbouring finite points, never across a gap."""
        from casrotor.seed.testdata import interpolate_gapped
        v = float(interpolate_gapped(c.mu, c.damping, [mu])[0])
        if not math.isfinite(v):
            raise NotComputed(f"{c.analysis}/{c.aero}/theta0={c.theta0_deg:g}: no value at mu={mu:g}")
        return v

    def diff(self, a, b, lo, hi):
        """b - a at the common converged mu in [lo, hi]."""
        xa, ya = self.window(a, lo, hi)
        xb, yb = self.window(b, lo, hi)
        common = np.intersect1d(np.round(xa, 9), np.round(xb, 9))
        if len(common) < 1:
            raise NotComputed("no common converged points")
        fa = dict(zip(np.round(xa, 9), ya))
        fb = dict(zip(np.round(xb, 9), yb))
        return common, np.array([fb[m] - fa[m] for m in common])

    def spread(self, cs, lo, hi):
        """Max over mu of (max - min) among curves."""
        grid = None
        for c in cs:
            x, _ = self.window(c, lo, hi)
            grid = set(np.round(x, 9)) if grid is None else grid & set(np.round(x, 9))
        if not grid:
            raise NotComputed("no common converged points")
        vals = np.array([[self.at(c, m) for c in cs] for m in sorted(grid)])
        return float(np.max(vals.max(axis=1) - vals.min(axis=1)))

    def between(self, mid, a, b, lo, hi, share=0.75):
        """Share of common points where ``mid`` lies between ``a`` and ``b`` (tolerance CLOSE/3)."""
        xs, da = self.diff(a, mid, lo, hi)
        _, db = self.diff(b, mid, lo, hi)
        n = min(len(da), len(db))
        inside = (da[:n] * db[:n] <= 0) | (np.minimum(abs(da[:n]), abs(db[:n])) <= CLOSE / 3)
        return float(inside.mean()) >= share, float(inside.mean())

    def summary(self, c, mus=(0.0, 0.25, 0.4)):
        """Damping at a few advance ratios and at the last computed one, e.g. '+0.08@0 ...'."""
        parts = []
        for m in tuple(mus) + (float(c.mu[-1]),):
            try:
                parts.append(f"{self.at(c, m):+.3f}@{m:g}")
            except NotComputed:
                parts.append(f"gap@{m:g}")
        return " ".join(parts)

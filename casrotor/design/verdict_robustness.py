"""The seed statements re-judged on variant rotors (issue 15): the branches of one variant
(casrotor.design.variants) solved as continuations in mu, judged with the project's own
criteria (casrotor.seed.statements), and the verdicts of many variants reduced to a robustness
verdict per statement ("agrees for all sampled rotors", "differs for all", "depends on X").

branch_rows solves any of the seed's five analyses (ANALYSIS_BY_KEY: the rigid blade, elastic
flap-lag, flap-lag-torsion G = 0 and G = 1, modified flap-lag-torsion) with any theory; which
branches are solved is the study script's choice, so a statement whose curves were not solved
on a variant is "not computed" there and counts for nothing. Where a statement is a conjunction
whose rigid half can be judged (10, 21), the rigid half is judged as its own row: if the rigid
half differs, the statement differs whatever the elastic half does.

Stall-onset metrics (hypothesis 1 of docs/correlation.md), per analysis and collective:
onset mu = the first mu at which |sigma_qs - sigma_lin| > CLOSE (0.03 1/s), and the trough =
the mu of the least quasisteady damping in 0.1 <= mu <= 0.55 with its value [1/s].
"""

from __future__ import annotations

import math

import numpy as np

from casrotor.seed.curves import curves_from_rows
from casrotor.seed.statements import evaluate_statements
from casrotor.seed.statements.criteria import s_drop, s_trend
from casrotor.seed.statements.query import CLOSE, SHORT_GRID, SHORT_SOLUTION, CurveQuery, NotComputed

RIGID = "rigid-flap-lag"
ELASTIC = ("flap-lag", "flt-G0", "flt-G1", "modified-flt")  # the seed's elastic analyses
SEED_MUS = tuple(round(0.05 * i, 2) for i in range(12))  # 0 .. 0.55, the seed figures' grid
BRANCHES = tuple((aero, th) for aero in ("linear", "quasisteady") for th in (0.0, 3.0))
# The rigid halves of conjunctions: (label, figure, text, criterion); the full statement needs
# the elastic flap-lag curve too.
RIGID_HALVES = (
    ("10R", "6b", "Rigid (half of 10): increasing damping with mu already at mu <= 0.25",
     s_trend(RIGID, "linear", 3.0, 0.0, 0.25, "increasing")),
    ("21R", "7b", "Rigid (half of 21): loses damping for mu > 0.4 (quasisteady)",
     s_drop(RIGID, "quasisteady", 3.0, 0.40)),
)


def branch_rows(variant, aero, theta0_deg, mus=SEED_MUS, intervals=40, degree=4, analysis=RIGID,
                max_iter=None, max_halvings=3):
    """Tidy rows (casrotor.seed.curves format) of one branch of ``variant``: ``analysis`` a key of
    casrotor.seed.settings.ANALYSIS_BY_KEY (the rigid blade, flap-lag, flt-G0, flt-G1,
    modified-flt), the theory's default spanwise mesh; one row per point and Floquet mode; an
    unconverged point is one lag-1 row with converged False. max_iter: IPOPT iterations per
    solve (None: the theory's default, casrotor.blade.solve_budgets); max_halvings: step
    halvings of the continuation before a point is given up."""
    return solve_branch(variant, aero, theta0_deg, mus, intervals, degree, analysis, max_iter, max_halvings)[0]


def solve_branch(variant, aero, theta0_deg, mus=SEED_MUS, intervals=40, degree=4, analysis=RIGID,
                 max_iter=None, max_halvings=3):
    """(rows, branch, method) of branch_rows, with the solved casrotor.sweep.continuation Branch
    (its points' orbits start the sensitivity solves of casrotor.design.identify) and the
    Collocation it was solved with."""
    from casrotor.blade.solve_budgets import default_max_iter
    from casrotor.periodic.collocation import Collocation
    from casrotor.rotor.operating import OperatingPoint
    from casrotor.seed.settings import ANALYSIS_BY_KEY
    from casrotor.sweep.continuation import continuation
    a = ANALYSIS_BY_KEY[analysis]
    base = OperatingPoint.from_degrees(mu=mus[0], alpha_s_deg=16.0, theta0_deg=theta0_deg, coupling=0.0,
                                       G=a.G or 0.0)
    method = Collocation(intervals=intervals, degree=degree, max_iter=max_iter or default_max_iter(aero))
    branch = continuation(variant.rotor, base, "mu", list(mus), blade=variant.blade(a.structure, aero),
                          method=method, max_halvings=max_halvings)
    rows = []
    common = {"analysis": analysis, "aero": aero, "theta0_deg": float(theta0_deg), "accuracy_per_s": ""}
    for pt in branch.points:
        if pt.result is None:
            rows.append(common | {"mu": float(pt.value), "label": "lag-1", "damping_per_s": "",
                                  "frequency_per_rev": "", "converged": False, "tracking": pt.tracking})
            continue
        for m in pt.result.floquet.modes:
            rows.append(common | {"mu": float(pt.value), "label": m.label, "damping_per_s": float(m.damping_per_s),
                                  "frequency_per_rev": float(m.frequency_per_rev), "converged": True,
                                  "tracking": pt.tracking})
    return rows, branch, method


def judge(rows) -> dict:
    """{statement id: (verdict, evidence)} on the curves of ``rows``: the catalogue's 53 by index
    ("0" .. "52") and the rigid halves ("10R", "21R")."""
    curves = curves_from_rows(rows)
    out = {str(i): (r["verdict"], r["evidence"]) for i, r in enumerate(evaluate_statements(curves))}
    for label, _fig, _text, check in RIGID_HALVES:
        try:
            out[label] = check(CurveQuery(curves))
        except NotComputed as exc:
            out[label] = ("not computed", str(exc))
    return out


def stall_metrics(rows, analysis=RIGID) -> dict:
    """Hypothesis-1 metrics of ``analysis`` per collective (module docstring): onset_mu_<th>,
    trough_mu_<th>, trough_per_s_<th>, prefixed "<analysis>_" for an analysis other than the
    rigid blade (NaN where a curve is missing)."""
    curves = curves_from_rows(rows)
    out = {}
    pre = "" if analysis == RIGID else f"{analysis}_"
    for th in (0.0, 3.0):
        lin, qs = curves.get((analysis, "linear", th)), curves.get((analysis, "quasisteady", th))
        onset = trough_mu = trough = math.nan
        if lin is not None and qs is not None:
            d = np.abs(qs.damping - np.interp(qs.mu, lin.mu, lin.damping))
            over = np.nonzero(np.isfinite(d) & (d > CLOSE))[0]
            onset = float(qs.mu[over[0]]) if len(over) else math.inf
            m = (qs.mu >= 0.1 - 1e-9) & np.isfinite(qs.damping)
            if m.any():
                i = int(np.argmin(np.where(m, qs.damping, np.inf)))
                trough_mu, trough = float(qs.mu[i]), float(qs.damping[i])
        out[f"{pre}onset_mu_{th:g}"], out[f"{pre}trough_mu_{th:g}"], out[f"{pre}trough_per_s_{th:g}"] = (
            onset, trough_mu, trough)
    return out


def damping_at(rows, aero, theta0_deg, mu, analysis=RIGID) -> float:
    """Lag damping [1/s] of one branch (``analysis`` x ``aero`` x theta0) at one mu of the grid
    (NaN if unconverged or not solved)."""
    for r in rows:
        if (r["analysis"] == analysis and r["aero"] == aero and float(r["theta0_deg"]) == theta0_deg and abs(float(r["mu"]) - mu) < 1e-9
                and r["label"] == "lag-1" and r["damping_per_s"] != ""):
            return float(r["damping_per_s"])
    return math.nan


def _unjudgeable(sid, verdicts, nominal_evidence) -> str | None:
    """Why statement ``sid`` cannot be judged for any sampled rotor, or None: the nominal rotor
    and at least one variant fail on the model's own solution (query.SHORT_SOLUTION: too few converged, unambiguous points in a
    window), no rotor fails on a window the mu grid leaves short (query.SHORT_GRID), and the
    other rotors lack the branch. Only the first NotComputed of a criterion is seen, so this
    says what stopped the judging, not that every other branch it reads was fine."""
    if SHORT_SOLUTION not in nominal_evidence:
        return None
    texts = [v[sid] for vid, v in verdicts.items() if vid != "nominal"]
    if any(word != "not computed" or SHORT_GRID in text for word, text in texts):
        return None
    if not any(SHORT_SOLUTION in text for _word, text in texts):  # the nominal rotor alone
        return f"not judgeable on the nominal rotor ({nominal_evidence}); not solved on the variants"
    return f"not judgeable for any sampled rotor ({nominal_evidence})"


def robustness(verdicts: dict, oat: dict, nominal: dict, missing="not computed on the rigid blade") -> dict:
    """Robustness verdict per statement id.

    verdicts: {variant id: {statement id: (verdict, evidence)}} over every variant run (nominal,
    one-at-a-time ends, joint sample); oat: {variant id: (unknown, value)} for the one-at-a-time
    variants; nominal: the nominal variant's verdicts. Returns {statement id: {"verdict": text,
    "counts": {verdict: n}, "flips": [(unknown, value, verdict)]}}: "agrees for all sampled
    rotors" / "differs for all sampled rotors" / ``missing`` (no variant computed it) / "not
    judgeable for any sampled rotor (<why>)" (the lag mode leaves too few unambiguous points in
    a window the criterion reads, on the nominal rotor and on every variant that solved the
    branch: ``_unjudgeable``) /
    "needs test data" / "mechanism, not checked" / "depends on X, Y" (X the unknowns whose one-at-a-time end
    changes the nominal verdict; "depends (joint sample only)" when only a joint sample flips it)."""
    out = {}
    for sid, (nom, _ev) in nominal.items():
        counts = {}
        for vid, v in verdicts.items():
            counts[v[sid][0]] = counts.get(v[sid][0], 0) + 1
        judged = {k: n for k, n in counts.items() if k in ("agrees", "differs")}
        flips = [(u, val, verdicts[vid][sid][0]) for vid, (u, val) in oat.items()
                 if nom in ("agrees", "differs") and verdicts[vid][sid][0] in ("agrees", "differs")
                 and verdicts[vid][sid][0] != nom]
        if not judged:
            word = {"needs test data": "needs test data", "mechanism, not checked": "mechanism, not checked"}.get(
                nom, missing)
            if word == missing:
                word = _unjudgeable(sid, verdicts, _ev) or word
        elif len(judged) == 1:
            word = f"{next(iter(judged))} for all sampled rotors"
            if sum(counts.values()) > sum(judged.values()):
                word += " (where computed)"
        elif flips:
            word = "depends on " + ", ".join(sorted({u for u, _, _ in flips}))
        else:
            word = "depends (joint sample only)"
        out[sid] = {"verdict": word, "counts": counts, "flips": flips}
    return out


def bisect_flip(evaluate, lo, hi, v_lo, steps=4):
    """Threshold of an unknown where a verdict flips: ``evaluate(x)`` -> verdict, v_lo the verdict
    at ``lo`` (the other end differs). Returns (x_left, x_right, verdict_left, verdict_right)
    bracketing the flip after ``steps`` halvings; a verdict that is neither end's (not computed)
    at a midpoint stops the search there."""
    a, b, va = lo, hi, v_lo
    vb = None
    for _ in range(steps):
        mid = 0.5 * (a + b)
        vm = evaluate(mid)
        if vm == va:
            a = mid
        elif vm in ("agrees", "differs"):
            b, vb = mid, vm
        else:
            break
    return a, b, va, vb

"""The seed figures' data: tidy CSV rows (one per point and Floquet mode), and the lag-mode
curves (Curve) read from them, as written or as read back from ``seed_figures.csv``.

An unconverged point is one row with converged=False and empty damping/frequency, and a NaN
(a gap) in its curve, never a number.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass, field

import numpy as np

from casrotor.errors import InputError
from casrotor.io import read_csv

CSV_COLUMNS = ("analysis", "structure", "G", "aero", "theta0_deg", "alpha_s_deg", "coupling",
               "rpm", "mu", "label", "damping_per_s", "frequency_per_rev", "accuracy_per_s",
               "periodicity_residual", "eigen_closure", "thrust_coefficient", "converged",
               "tracking", "method", "message")
CSV_NAME = "seed_figures.csv"
# rotor-level rows (casrotor.seed.branch, issue 18): ROTOR_PREFIX + the fixed-frame name
ROTOR_PREFIX = "rotor "
ROTOR_LAG_MODES = ("lag-1 regressing", "lag-1 collective", "lag-1 progressing")


def _blank(v):
    """Empty cell for a missing number (an unconverged point never shows as a number)."""
    return "" if v is None or (isinstance(v, float) and not math.isfinite(v)) else v


def outcome_rows(outcome: dict) -> list:
    """Tidy CSV rows of one branch outcome (casrotor.seed.branch.solve_branch), one per point
    and mode."""
    s = outcome["spec"]
    common = {"analysis": s["analysis"], "structure": s["structure"],
              "G": "" if s["G"] is None else s["G"], "aero": s["aero"],
              "theta0_deg": s["theta0_deg"], "alpha_s_deg": s["alpha_s_deg"],
              "coupling": s["coupling"], "rpm": outcome.get("rpm", "")}
    rows = []
    for p in outcome["points"]:
        pc = common | {"mu": p["mu"], "converged": p["converged"], "tracking": p["tracking"],
                       "method": p["method"], "message": p["message"],
                       "periodicity_residual": _blank(p["periodicity_residual"]),
                       "eigen_closure": _blank(p["eigen_closure"]),
                       "thrust_coefficient": _blank(p["thrust_coefficient"])}
        if not p["converged"] or not p["modes"]:
            rows.append(pc | {"label": "lag-1", "damping_per_s": "", "frequency_per_rev": "",
                              "accuracy_per_s": "", "converged": False})
            continue
        for m in p["modes"]:
            rows.append(pc | {"label": m["label"], "damping_per_s": m["damping_per_s"],
                              "frequency_per_rev": m["frequency_per_rev"],
                              "accuracy_per_s": _blank(m["accuracy_per_s"])})
    return rows


@dataclass
class Curve:
    """The lag-mode damping of one branch: mu, damping [1/s] (NaN = unconverged), frequency
    [/rev], mesh-check change ``accuracy`` [1/s]."""

    analysis: str
    aero: str
    theta0_deg: float
    mu: np.ndarray
    damping: np.ndarray
    frequency: np.ndarray
    accuracy: np.ndarray = field(default=None)
    tracking: tuple = field(default=None)  # casrotor.sweep.continuation's mode-tracking verdict per point
    # the other (more damped) half of a split lag pair, else NaN; on a rotor curve, the more
    # damped locked mode wherever the rotor's lag-1 modes split (_rotor_split_partner)
    partner: np.ndarray = field(default=None)

    @property
    def n_failed(self) -> int:
        """Points without a lag damping: unconverged, or no mode labelled lag-1."""
        return int(np.sum(~np.isfinite(self.damping)))

    @property
    def flagged(self) -> np.ndarray:
        """Converged points whose tracking flags concern the lag mode (lag-1 switched, lost, a
        low MAC or a frequency jump; flags of other modes do not mark the lag curve)."""
        from casrotor.floquet.tracking import flags_for
        if self.tracking is None:
            return np.zeros(len(self.mu), bool)
        return np.array([bool(flags_for(t, "lag-1")) for t in self.tracking]) & np.isfinite(self.damping)


def _lag_points(rows, label="lag-1"):
    """Per branch key: [(mu, damping, frequency, accuracy, tracking)] of the rows of ``label``,
    every mu seen, and {(key, mu): [(label, damping, frequency)]} of all lag-kind modes."""
    acc: dict = {}
    seen: dict = {}
    lag_rows: dict = {}
    for r in rows:
        key = (r["analysis"], r["aero"], float(r["theta0_deg"]))
        seen.setdefault(key, set()).add(float(r["mu"]))
        if str(r["label"]).startswith("lag-") and r["damping_per_s"] not in ("", None):
            lag_rows.setdefault((key, float(r["mu"])), []).append(
                (r["label"], float(r["damping_per_s"]), float(r["frequency_per_rev"])))
        if r["label"] != label:
            continue
        ok = str(r["converged"]) in ("True", "true", "1")
        d = float(r["damping_per_s"]) if ok and r["damping_per_s"] != "" else math.nan
        f = float(r["frequency_per_rev"]) if ok and r["frequency_per_rev"] != "" else math.nan
        a = float(r["accuracy_per_s"]) if ok and r.get("accuracy_per_s", "") not in ("", None) else math.nan
        acc.setdefault(key, []).append((float(r["mu"]), d, f, a, str(r.get("tracking", "") or "")))
    return acc, seen, lag_rows


def curves_from_rows(rows, label: str = "lag-1") -> dict:
    """{(analysis, aero, theta0_deg): Curve} of the lag mode ("lag-1") from tidy rows (as
    written, or as read back from the CSV as strings). Another ``label`` (a rotor-level mode,
    "rotor lag-1 regressing", casrotor.seed.branch.ROTOR_PREFIX): the curves of the branches
    that have rows of that label, with ``partner`` set at the points where the rotor has a
    split lag pair (``_rotor_split_partner``)."""
    acc, seen, lag_rows = _lag_points(rows, label)
    if label != "lag-1":
        seen = {k: v for k, v in seen.items() if k in acc}
        lag_rows = _rotor_lag_rows(rows)
    for key, mus in seen.items():  # a converged point without a mode labelled lag-1: a gap
        have = {p[0] for p in acc.get(key, [])}
        for mu in sorted(mus - have):
            acc.setdefault(key, []).append((mu, math.nan, math.nan, math.nan, "no mode labelled lag-1"))
    out = {}
    for key, pts in acc.items():
        pts.sort(key=lambda p: p[0])
        arr = np.array([p[:4] for p in pts], dtype=float)
        partner = np.array([_rotor_split_partner(lag_rows.get((key, p[0]), ()), label) if label != "lag-1"
                            else _split_partner(lag_rows.get((key, p[0]), ()), p[2]) for p in pts])
        out[key] = Curve(key[0], key[1], key[2], arr[:, 0], arr[:, 1], arr[:, 2], arr[:, 3],
                         tuple(p[4] for p in pts), partner)
    return out


def rotor_curve_sets(rows) -> dict:
    """{fixed-frame lag mode name: {(analysis, aero, theta0_deg): Curve}} of the rotor-level
    rows (only the modes that have rows)."""
    sets = {m: curves_from_rows(rows, ROTOR_PREFIX + m) for m in ROTOR_LAG_MODES}
    return {m: c for m, c in sets.items() if c}


def _split_partner(lag_modes, frequency) -> float:
    """Damping of the other half of a split lag pair: another lag-kind mode at the same
    frequency as lag-1 (two real multipliers, frequency locked at a multiple of 1/2 rev), or
    NaN. The labelling calls the less damped one lag-1 (casrotor.floquet.analysis._label), so
    lag-1 is the half that decides stability and this is the more damped other half."""
    if not math.isfinite(frequency):
        return math.nan
    others = [d for lab, d, f in lag_modes if lab != "lag-1" and abs(f - frequency) < 1e-6]
    return min(others) if others else math.nan


def _rotor_lag_rows(rows) -> dict:
    """{(branch key, mu): [(label, damping, frequency)]} of the converged rotor-level lag-kind
    rows ("rotor lag-..."), the modes among which a rotor split pair is looked for."""
    out: dict = {}
    for r in rows:
        if not str(r["label"]).startswith(ROTOR_PREFIX + "lag-") or r["damping_per_s"] in ("", None):
            continue
        if str(r["converged"]) not in ("True", "true", "1"):
            continue
        key = (r["analysis"], r["aero"], float(r["theta0_deg"]))
        out.setdefault((key, float(r["mu"])), []).append(
            (r["label"], float(r["damping_per_s"]), float(r["frequency_per_rev"])))
    return out


# A multiplier on the real axis has a rotating-frame frequency of exactly k/2 /rev; what the
# labelling prints is that value to round-off (4e-16 in the seed runs with dynamic inflow), while
# the closest unlocked rotor lag mode there is 2.4e-4 /rev from 1/2 (flt-G1, linear, theta0 3,
# mu 0.5, the regressing mode next to a lock). 1e-6 separates the two by over two orders.
_LOCK_TOL_PER_REV = 1e-6


def _rotor_split_partner(rotor_lag_modes, label) -> float:
    """At a rotor point where two rotor lag modes, one of them a "rotor lag-1 ..." mode, are
    locked at the same k/2 /rev (a split lag pair of the first lag mode: two real multipliers),
    the damping [1/s] of the most damped locked mode other than the curve's own (``label``),
    else NaN. Through a split the fixed-frame names (regressing, collective, progressing) of the
    rotor's first lag modes are not defined (the cyclic modes next to the lock carry frequencies
    2.4e-4-2.8e-3 /rev off it, and the locked pair is named by proximity), so every rotor lag-1
    curve of that point is marked, not only the locked pair's: no statement is judged on the
    rotor there, as none is on a blade split (Query.c). For a curve outside the locked pair
    the value is the pair's more damped half, not a half of its own."""
    by_half: dict = {}
    for lab, d, f in rotor_lag_modes:
        k = round(2.0 * f)
        if abs(f - k / 2.0) < _LOCK_TOL_PER_REV:
            by_half.setdefault(k, []).append((lab, d))
    locked = [modes for modes in by_half.values()
              if len(modes) >= 2 and any(lab.startswith(ROTOR_PREFIX + "lag-1 ") for lab, _ in modes)]
    others = [d for modes in locked for lab, d in modes if lab != label]
    return max(others) if others else math.nan


def read_results_csv(path) -> list:
    """Rows of a seed_figures.csv written by an earlier run (to re-plot or correlate)."""
    if not os.path.isfile(path):
        raise InputError(f"results file {path!r} does not exist")
    rows = read_csv(path)
    if not rows:
        raise InputError(f"results file {path!r} has no rows")
    missing = [c for c in ("analysis", "aero", "theta0_deg", "mu", "label", "damping_per_s",
                           "converged") if c not in rows[0]]
    if missing:
        raise InputError(f"results file {path!r} lacks column(s) {', '.join(missing)}")
    return rows

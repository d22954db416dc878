"""The accuracy certificate of one stability point, over every discretisation it was made in.

The lag damping of a soft-inplane blade is a small difference of large terms, so each
discretisation can move it by more than the tolerance. Three are estimated, each by its own
refinement from the current discretisation, warm-started from the current orbit where the
state vector is unchanged:

- ``time``: the periodic method's mesh (collocation: twice the intervals; shooting: twice the
  segments and tighter integrator tolerances; the method's own ``refined()``);
- ``spanwise``: the aerodynamic quadrature (twice the elements, same Gauss points each; where
  that would exceed the theory's station limit, one more Gauss point per element instead,
  ``spanwise_refinement``);
- ``modes``: the modes per motion of an elastic blade (two more, MODE_STEP).

The estimate of each is the change of the lag-mode damping under its refinement: an estimate of
the current result's error in that discretisation (the refined result is the more accurate one,
so the change is dominated by the current error). The certificate's total is their sum; the
result is ``certified`` only when the sum is below the tolerance. Otherwise the discretisation
with the largest estimate is replaced by its refinement (whose result is already at hand) and
all are estimated again, up to ``max_refinements`` times (default 6: two or three kinds, each
of which may need two or three doublings from a coarse start). The result returned is the one at the
final discretisation, with the estimates that belong to it.
"""

from __future__ import annotations

from dataclasses import replace

from casrotor.blade.model import SpanwiseMesh

MAX_MODES = 8   # structure.registry accepts 1..8 modes per motion
# Modes are refined two at a time: the lag damping does not converge monotonically with the
# modes per motion (flap-lag spring model, hover, theta0 = 3 deg, N = 16, 5 x 2 stations:
# 1, 2, 3, 4 modes give 0.14978, 0.14944, 0.14877, 0.14871 1/s), so one more mode can change it
# by half of what two more do (1 -> 2: 3.4e-4, 1 -> 3: 1.0e-3 against a true error of 1.1e-3).
MODE_STEP = 2


def structural_damping_change(a, b) -> float:
    """Largest |change| of damping [1/s] over modes that carry the same structural label."""
    labels = [m.label for m in a.floquet.modes if not m.label.startswith("aero")]
    worst = 0.0
    for label in labels:
        try:
            worst = max(worst, abs(a.floquet.mode(label).damping_per_s - b.floquet.mode(label).damping_per_s))
        except KeyError:
            return float("inf")  # the modes do not correspond: no certificate
    return worst


def lag_damping_change(a, b) -> float:
    """|change| of the lag-mode damping [1/s]; inf if either result has no lag mode."""
    try:
        return abs(a.lag_mode.damping_per_s - b.lag_mode.damping_per_s)
    except KeyError:
        return float("inf")


def max_stations(aero: str) -> int:
    """Most spanwise stations a refinement may use. With a dynamic-stall theory each station
    adds 4 (Beddoes-Leishman) or 7 (ONERA) states, and one solve at 20 stations (144 states on
    the rigid blade) already takes minutes on 2 cores; the states-free theories only pay
    integrand evaluations."""
    return 100 if aero in ("linear", "quasisteady") else 20


def refinements(method, blade) -> dict:
    """{kind: (method, blade) or None}: the one-step refinement of each discretisation of the
    point; None where it is not attempted (spanwise beyond max_stations, modes beyond
    MAX_MODES), so that the certificate cannot claim that discretisation."""
    spanwise = spanwise_refinement(blade.mesh, max_stations(blade.aero))
    out = {"time": (method.refined(), blade),
           "spanwise": (method, blade.with_(mesh=spanwise)) if spanwise is not None else None}
    if blade.elastic:
        out["modes"] = ((method, blade.with_(n_modes=min(blade.n_modes + MODE_STEP, MAX_MODES)))
                        if blade.n_modes < MAX_MODES else None)
    return out


def spanwise_refinement(mesh: SpanwiseMesh, limit: int):
    """The refinement of a spanwise mesh: twice the elements when that stays within ``limit``
    stations, else one more Gauss point per element when that does, else None.

    Doubling the elements is the refinement whose error ratio is known for a smooth integrand
    (2^(2p) for p Gauss points); the extra Gauss point is the cheaper one (5 x 3 -> 5 x 4 is 20
    stations, 10 x 3 would be 30) and is what lets a stall theory's default (5 x 3,
    casrotor.blade.defaults) be estimated at all within the 20-station limit. Rigid blade,
    ONERA dynamic stall, mu = 0.3, theta0 = 3 deg, alpha_s = 16 deg: 5 x 2, 5 x 3, 5 x 4 give
    -0.38749, -0.39019, -0.39071 1/s, changes of 2.7e-3 and 5.2e-4 (docs/validation.md,
    "Spanwise quadrature")."""
    doubled = SpanwiseMesh(2 * mesh.elements, mesh.points)
    if doubled.elements * doubled.points <= limit:
        return doubled
    extra = SpanwiseMesh(mesh.elements, mesh.points + 1)
    return extra if extra.elements * extra.points <= limit else None


def describe_discretisation(kind: str, method, blade) -> str:
    """Short text of the discretisation ``kind`` of (method, blade)."""
    if kind == "time":
        return method.describe()
    if kind == "spanwise":
        return f"{blade.mesh.elements} elements x {blade.mesh.points} Gauss point(s)"
    return f"{blade.n_modes} modes per motion"


def certify_point(solve, method, blade, tol: float, guess=None, max_refinements: int = 6):
    """Solve and certify one point. ``solve(method, blade, guess)`` returns a StabilityResult;
    it must cope with a ``guess`` whose state count differs from the blade's: a refined spanwise
    mesh adds stall states (casrotor.blade.stability carries the orbit over by interpolating them
    along the span, casrotor.blade.span_remap), one more mode adds structural ones (a cold start).

    Returns the result at the final discretisation with ``accuracy`` extended by
    ``discretisations`` (one entry per kind: kind, used, refined_to, error_estimate_per_s),
    damping_error_estimate_per_s (their sum), structural_damping_change_per_s (largest change
    of any structural mode's damping over the refinements), tolerance_per_s, refinements (how
    many times a discretisation was refined) and ``certified``."""
    base = solve(method, blade, guess)
    limit = None
    for level in range(max_refinements + 1):
        entries, results = estimate_all(solve, method, blade, base)
        total = sum(e["error_estimate_per_s"] for e in entries)
        if total <= tol or level == max_refinements:
            break
        worst = max(entries, key=lambda e: e["error_estimate_per_s"])["kind"]
        step = refinements(method, blade)[worst]
        if step is None or refinements(*step)[worst] is None:
            # the refined discretisation's own error could not be estimated: stop here, with
            # the estimates of this one, rather than pay for solves that cannot certify
            limit = f"{worst} not refined further (limit of casrotor.blade.certificate)"
            break
        method, blade = step
        base = results[worst]
    accuracy = dict(base.accuracy, discretisations=entries, damping_error_estimate_per_s=total,
                    structural_damping_change_per_s=max((structural_damping_change(base, r)
                                                         for r in results.values()), default=0.0),
                    tolerance_per_s=tol, refinements=level, certified=bool(total <= tol))
    if limit is not None:
        accuracy["refinement_limit"] = limit
    return replace(base, accuracy=accuracy)


def estimate_all(solve, method, blade, base):
    """(entries, results): each discretisation's error estimate for the result ``base`` at
    (method, blade), by one refinement each; a refinement not attempted gives an infinite
    estimate (no certificate) and says why in ``refined_to``."""
    entries, results = [], {}
    for kind, step in refinements(method, blade).items():
        used = describe_discretisation(kind, method, blade)
        if step is None:
            entries.append({"kind": kind, "used": used, "refined_to": "not attempted (limit)",
                            "error_estimate_per_s": float("inf")})
            continue
        results[kind] = solve(*step, base.orbit)
        entries.append({"kind": kind, "used": used, "refined_to": describe_discretisation(kind, *step),
                        "error_estimate_per_s": lag_damping_change(base, results[kind])})
    return entries, results

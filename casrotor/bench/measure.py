"""The benchmark's worker: cold, warm and step timings of one (model, method) stability point.

  cold   the first ``stability_point`` in a fresh process once the blade model is built (CasADi
         solver construction, solve from the zero state, Floquet analysis);
  warm   the same point again, warm-started from the cold orbit (the issue's measurement);
  step   the neighbouring point mu + 0.01, warm-started from the cold orbit (a sweep step).

``collocation-condensed`` is Collocation(condensed=True) (IPOPT on the node states,
casrotor.periodic.condensed_solve), ``collocation-condensed-jit`` the same with jit=True; ``collocation`` and
``collocation-jit`` are the full transcription (``condensed=False`` passed explicitly where the tree's
Collocation has the field: since issue 16 its default chooses per problem, see
Collocation.uses_condensed). ``collocation-jit`` compiles the point functions first (``jit=True``, passed explicitly) and
times that compile (or the load of the cached library) on its own as ``compile_s``; "cold" is
then the first solve after it, as for a model built earlier. ``shooting-jit`` is Shooting(jit=True)
(compiled CVODES right-hand sides), its compile timed the same way (``Shooting.prepare``). Shooting on the dynamic-stall
models uses tol = 1e-9 (marked "shooting*"): their table look-ups make the residual noisy at
~1e-10 (the default tol), where Newton stalls.

With ``spec["inflow"] == "dynamic"`` the point is the whole rotor of ``spec["blades"]`` blades
with Pitt-Peters inflow (rotor_stability_point, its default route; the blade orbit that starts
it solved inside every point): cold the first rotor point, warm the same point again with
every solver built, step mu + 0.01 the same way; n_x the rotor's states, the lag damping and
(rotating-frame) frequency those of "lag-1 regressing", thrust the rotor's mean C_T.

Imported by worker processes (see casrotor.bench.harness): casrotor only inside functions.
"""

from __future__ import annotations

from .harness import peak_rss_mb, timed
from .scipy_baseline import scipy_case
from .tree_api import TreeAPI

STEP_MU = 0.01
COLLOCATIONS = ("collocation", "collocation-condensed", "collocation-jit", "collocation-condensed-jit")


def _method(api, spec, rotor, op, out):
    """The spec's method object (timing the jit compile into ``out``)."""
    if spec["method"] in COLLOCATIONS:
        intervals = spec.get("intervals") or api.default_intervals(spec["aero"])
        jit = spec["method"].endswith("-jit")
        condensed = "condensed" in spec["method"]
        method = api.collocation(intervals=intervals, jit=jit, condensed=condensed)
        if jit:
            problem = api.periodic_problem(api.blade_model(rotor, spec["structure"], spec["aero"]), op)
            _, out["compile_s"], _ = timed(lambda: api.point_functions(method, problem))
        return method
    stall = spec["aero"] == "dynamic-stall"
    out["method"] = spec["method"] + ("*" if stall else "")
    method = api.Shooting(**({"tol": 1e-9} if stall else {}), **({"jit": True} if spec["method"] == "shooting-jit" else {}))
    if spec["method"] == "shooting-jit":
        problem = api.periodic_problem(api.blade_model(rotor, spec["structure"], spec["aero"]), op)
        _, out["compile_s"], _ = timed(lambda: method.prepare(problem))
    return method


def rotor_case(out, api, spec, rotor, op, op2, method):
    """``casrotor_case`` for the rotor-level point (module docstring)."""
    from casrotor.rotorsystem.stability import rotor_stability_point
    blade = api._blade(spec["structure"], spec["aero"])

    def point(o):
        return rotor_stability_point(rotor, o, blade, n_blades=int(spec["blades"]), inflow="dynamic", method=method)
    cold, out["cold_s"], out["cold_cpu_s"] = timed(lambda: point(op))
    warm, out["warm_s"], out["warm_cpu_s"] = timed(lambda: point(op))
    step, out["step_s"], out["step_cpu_s"] = timed(lambda: point(op2))
    lag = cold.mode("lag-1 regressing")
    out |= {"n_x": cold.model.n_x, "inflow": "dynamic", "blades": int(spec["blades"]),
            "cold_iter": cold.orbit.stats.get("iterations"), "warm_iter": warm.orbit.stats.get("iterations"),
            "step_iter": step.orbit.stats.get("iterations"), "lag_damping_per_s": lag.damping_per_s,
            "lag_frequency_per_rev": lag.rotating_frequency_per_rev,
            "thrust_coefficient": float(cold.mean_loads[0])}


def casrotor_case(out, api, spec, rotor, op, op2):
    """Fill ``out`` with cold, warm and step timings of ``stability_point`` by spec's method."""
    method = _method(api, spec, rotor, op, out)
    if spec.get("inflow") == "dynamic":
        return rotor_case(out, api, spec, rotor, op, op2, method)

    def point(o, guess=None):
        return api.stability_point(rotor, o, spec["structure"], spec["aero"], method, guess)
    cold, out["cold_s"], out["cold_cpu_s"] = timed(lambda: point(op))
    warm, out["warm_s"], out["warm_cpu_s"] = timed(lambda: point(op, cold.orbit))
    step, out["step_s"], out["step_cpu_s"] = timed(lambda: point(op2, cold.orbit))
    out |= {"cold_iter": cold.orbit.stats.get("iterations"), "warm_iter": warm.orbit.stats.get("iterations"),
            "step_iter": step.orbit.stats.get("iterations"),
            "lag_damping_per_s": cold.lag_mode.damping_per_s,
            "lag_frequency_per_rev": cold.lag_mode.frequency_per_rev,
            "thrust_coefficient": cold.thrust_coefficient}


def worker(spec: dict) -> dict:
    """One (model, method) measurement at ``spec["point"]`` (OperatingPoint.from_degrees
    keywords), in this fresh process, with casrotor imported from ``spec["tree"]``."""
    import casrotor
    from casrotor.rotor import load_rotor
    api = TreeAPI(spec.get("spanwise", "seed"))
    out = {"structure": spec["structure"], "aero": spec["aero"], "method": spec["method"],
           "import_rss_mb": round(peak_rss_mb(), 1), "casrotor_file": casrotor.__file__,
           "inflow": "uniform", "blades": 1}  # the isolated blade; rotor_case overrides both
    rotor = load_rotor()
    point = spec["point"]
    op = api.OperatingPoint.from_degrees(**point)
    op2 = api.OperatingPoint.from_degrees(**(point | {"mu": point["mu"] + STEP_MU}))
    model, out["model_s"], _ = timed(lambda: api.blade_model(rotor, spec["structure"], spec["aero"]))
    out["n_x"] = model.n_x
    if spec["method"] == "scipy":
        scipy_case(out, api, model, op)
    else:
        casrotor_case(out, api, spec, rotor, op, op2)
    out["peak_rss_mb"] = round(peak_rss_mb(), 1)
    return out

"""A solved blade orbit carried to another spanwise quadrature or more modes per motion, as the
start of a solve there.

The certificate (casrotor.blade.certificate) refines the spanwise mesh of a stall theory; the
refined model has other stations, so other aerodynamic states (``name@j`` per station j,
casrotor.blade.model), and the solved orbit could not start it: the refined solve started
cold. Here the structural states (and the unknowns z, the inflow) are copied, and each stall
state is interpolated linearly in the radius between the old stations (held constant outside
them); with more modes per motion (the certificate's mode refinement) the added modal
coordinates start at zero. The result is only a starting point for the solve on the new
discretisation, which then meets its own equations to IPOPT's tolerance; that it lands on the
same orbit as a cold start is checked (tests/blade/test_span_remap.py, slow case).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from casrotor.periodic.orbit import PeriodicOrbit

#: keys of PeriodicOrbit.stats under which a blade solve records what a remap needs
STATE_NAMES_KEY = "blade_state_names"
STATION_RADII_KEY = "blade_station_radii"


def _split(name: str):
    """'ca@3' -> ('ca', 3); a structural state 'beta' -> ('beta', None)."""
    if "@" in name:
        base, station = name.rsplit("@", 1)
        return base, int(station)
    return name, None


def interpolation_weights(radii, radius: float) -> np.ndarray:
    """Weights w over the stations ``radii`` (increasing) with sum_i w_i f(r_i) the linear
    interpolant of f at ``radius``; the end station's value outside them."""
    radii = np.asarray(radii, float)
    weights = np.zeros(len(radii))
    if radius <= radii[0]:
        weights[0] = 1.0
    elif radius >= radii[-1]:
        weights[-1] = 1.0
    else:
        i = int(np.searchsorted(radii, radius)) - 1
        t = (radius - radii[i]) / (radii[i + 1] - radii[i])
        weights[i], weights[i + 1] = 1.0 - t, t
    return weights


def station_map(old_names, old_radii, new_names, new_radii):
    """A function X_old (..., n_old) -> X_new (..., n_new), or None if the state sets differ
    other than by station and by added modes (other structure or theory, fewer modes).
    Structural states are copied by name, the modes the old model did not have start at zero,
    stall states are interpolated in the radius."""
    old_radii, new_radii = np.asarray(old_radii, float), np.asarray(new_radii, float)
    where = {}
    for i, name in enumerate(old_names):
        base, j = _split(name)
        where.setdefault(base, {})[j] = i
    structural_old = {n for n in old_names if _split(n)[1] is None}
    if not structural_old <= set(new_names):
        return None     # another structure, or fewer modes: nothing to carry over
    plan = []
    for name in new_names:
        base, j = _split(name)
        if j is None and name not in structural_old:
            plan.append(("zero", None))     # a mode the old model did not have starts at rest
            continue
        if base not in where:
            return None
        if j is None:
            plan.append(("copy", where[base][None]))
        else:
            columns = [where[base][k] for k in sorted(k for k in where[base] if k is not None)]
            if len(columns) != len(old_radii) or j >= len(new_radii):
                return None
            plan.append(("interp", (columns, interpolation_weights(old_radii, new_radii[j]))))

    def apply(x):
        x = np.asarray(x, float)
        out = np.empty(x.shape[:-1] + (len(plan),))
        for k, (kind, what) in enumerate(plan):
            if kind == "zero":
                out[..., k] = 0.0
            elif kind == "copy":
                out[..., k] = x[..., what]
            else:
                columns, weights = what
                out[..., k] = x[..., columns] @ weights
        return out
    return apply


def remap_orbit(orbit: PeriodicOrbit, new_names, new_radii) -> PeriodicOrbit | None:
    """``orbit`` (solved by casrotor.blade.stability, which records its state names and station
    radii in ``stats``) on the stations ``new_radii`` of a model with states ``new_names``; None
    when it cannot be carried over (no record, or states that differ other than by station)."""
    old_names, old_radii = orbit.stats.get(STATE_NAMES_KEY), orbit.stats.get(STATION_RADII_KEY)
    if old_names is None or old_radii is None:
        return None
    apply = station_map(old_names, old_radii, new_names, new_radii)
    if apply is None:
        return None
    stats = {k: v for k, v in orbit.stats.items() if k not in (STATE_NAMES_KEY, STATION_RADII_KEY)}
    if "collocation_states" in stats:
        stats["collocation_states"] = apply(stats["collocation_states"])
    return replace(orbit, x_nodes=apply(orbit.x_nodes), x_dense=apply(orbit.x_dense), stats=stats)

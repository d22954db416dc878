"""The ``branches/<name>.json`` files of a seed-figure run: one finished branch outcome each
(casrotor.seed.branch.solve_branch), written as it finishes, so an interrupted run can resume
with the branches it has."""

from __future__ import annotations

import json
import math
import os
from dataclasses import asdict

from casrotor.io import write_json
from casrotor.seed.settings import ALL_THEORIES, ANALYSES, EXTRA_ANALYSES, BranchSpec


def spec_id(spec: dict) -> str:
    """What identifies a branch's numbers (progress output excluded; ``jit`` included: the
    compiled equations agree only to ~1e-9)."""
    # the rotor-level fields only when set, so branch files written before they existed resume
    blade_alone = {"inflow": "uniform", "n_blades": 0, "frame": None}
    return json.dumps({k: v for k, v in spec.items()
                       if k != "verbose" and not (k in blade_alone and v == blade_alone[k])},
                      sort_keys=True, default=list)


def branch_file(spec: BranchSpec) -> str:
    rotor = f"_rotor{spec.n_blades}_{spec.inflow}" if spec.rotor_level else ""
    return f"{spec.analysis}_{spec.aero}_theta{spec.theta0_deg:g}{rotor}.json"


def save_branch(out_dir, spec: BranchSpec, outcome: dict) -> None:
    """Write one finished outcome (NaN as JSON null), atomically."""
    write_json(os.path.join(out_dir, "branches", branch_file(spec)), outcome)


def load_branch(out_dir, spec: BranchSpec):
    """An earlier run's outcome of exactly this branch (same spec), or None."""
    path = os.path.join(out_dir, "branches", branch_file(spec))
    try:
        with open(path) as fh:
            o = json.load(fh)
    except (OSError, ValueError):
        return None
    if not isinstance(o.get("spec"), dict) or spec_id(o["spec"]) != spec_id(asdict(spec)) or o.get("error"):
        return None
    for p in o["points"]:  # JSON null -> NaN
        for k in ("thrust_coefficient", "periodicity_residual", "eigen_closure", "wall_time_s"):
            p[k] = math.nan if p.get(k) is None else p[k]
        for m in p["modes"]:
            m["accuracy_per_s"] = math.nan if m.get("accuracy_per_s") is None else m["accuracy_per_s"]
    return o


def ordered(outcomes) -> list:
    """Finished outcomes in a stable order (figure order), whatever order they finished in."""
    order = {a.key: i for i, a in enumerate(ANALYSES + EXTRA_ANALYSES)}
    done = [o for o in outcomes if o is not None]
    return sorted(done, key=lambda o: (order[o["spec"]["analysis"]], ALL_THEORIES.index(o["spec"]["aero"]),
                                       o["spec"]["theta0_deg"]))

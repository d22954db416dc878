"""Which seed verdicts hold for any plausible rotor (issue 15): the rigid flap-lag blade's lag
damping over the unknowns' ranges (casrotor.design.assumptions), one unknown at a time at its
ends and on a Latin-hypercube sample of the joint range, each variant with its root springs
re-identified to Table 1 (casrotor.design.variants), the seed statements re-judged on every
variant (casrotor.design.verdict_robustness), tornado plots of the damping changes with the
exact-sensitivity predictions (casrotor.design.sensitivity) overlaid, and the flip thresholds.

    python scripts/assumption_study.py --out assumption_study            # default: 19 rotors, 76 branches
    python scripts/assumption_study.py --out assumption_study --resume   # reuse finished branches
    python scripts/assumption_study.py --samples 4 --out /tmp/a --quick  # linear theory, 4 mu points
    python scripts/assumption_study.py --elastic --out assumption_elastic --resume --workers 1
    python scripts/assumption_study.py --elastic --out assumption_elastic --judge-only   # tables from what is on disk

--elastic: the seed's five analyses (rigid, elastic flap-lag, flap-lag-torsion G = 0 and 1,
modified) one unknown at a time at its range ends on the coarse grid mu = 0, 0.15, 0.3, 0.45,
0.55, in the stages of ELASTIC_SCHEDULE (most informative first; --resume continues where a run
stopped), with linear and quasisteady theory and the rigid blade with dynamic stall.
--judge-only builds every table from the branches already on disk (unsolved ones are missing,
so the statements that read them are "not computed" on that variant).

Writes into --out: tasks/*.json (one per variant branch, for --resume), variants.csv (one row
per variant: values, metrics, verdicts), robustness.csv and robustness.md, tornado.csv,
tornado_<aero>.png, flips.csv, summary.json.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import time
import numpy as np

from casrotor import interrupts

from casrotor.design.assumptions import RIGID_STUDY, latin_hypercube, nominal_values, unknown
from casrotor.design.verdict_robustness import (BRANCHES, ELASTIC, RIGID, RIGID_HALVES, SEED_MUS, bisect_flip,
                                                branch_rows, damping_at, judge, robustness, stall_metrics)
from casrotor.errors import CasrotorError
from casrotor.io import write_csv, write_text
from casrotor.sweep.executors import ProcessExecutor

TORNADO_MUS = (0.0, 0.25, 0.4, 0.55)
# exact sensitivities available per theory (casrotor.design.rotor_parameters)
EXACT = {"linear": ("lock_number", "cd0", "cl0", "cm0", "lag_damping_ratio"),
         "quasisteady": ("lock_number", "lag_damping_ratio")}

# The elastic study (--elastic). Grid: coarse, so that the 8 elastic branches of one variant fit
# in minutes; it keeps a point in every window the criteria read (mu <= 0.25: 0, 0.15; "mu >
# 0.4": 0.45, 0.55; the stall region 0.3-0.45). Its verdicts are compared with the nominal
# rotor's verdicts on the same grid, not with docs/correlation.md's 0.05 grid.
ELASTIC_MUS = (0.0, 0.15, 0.3, 0.45, 0.55)
# Collocation intervals (degree 4) per theory. Linear: 20, measured on flt-G1, theta0 = 0, the
# grid above: 20 vs 40 intervals differ by at most 3.3e-5 1/s (at mu = 0.55), far below the
# criteria's CLOSE = 0.03 1/s. Stall theories: 40, which casrotor.blade.defaults documents as
# 1.7e-4 to 7.7e-4 1/s off the converged damping at stalled points (below 1e-3).
ELASTIC_INTERVALS = {"linear": 20, "quasisteady": 40, "dynamic-stall": 40}
# A point that does not converge costs (starts x (halvings + 1) x max_iter) IPOPT iterations:
# flt-G0, linear, theta0 = 3, mu 0.45 -> 0.55 (a split lag pair, a gap in docs/correlation.md
# too) took 160 s to give up at 40 iterations and 3 halvings on the shared cores. Good solves
# need 4-8 iterations cold and 3-4 warm (casrotor.blade.solve_budgets), so 30 keeps a margin of
# almost 4 over the worst cold solve (the dynamic-stall theories keep their own limit, 40); one
# halving lets a 0.15 step go through an intermediate point.
ELASTIC_MAX_ITER = {"linear": 30, "quasisteady": 30}
# A worker is replaced by a fresh process after this many branches: each variant rotor builds its
# own models and solvers, and the caches bound their number, not their bytes; two workers of the
# elastic study held 12 GB each after about 230 branches (session 7; the machine has 24 GB and
# no swap). A fresh worker costs a few seconds of model building against 3-100 s per branch.
TASKS_PER_WORKER = 40
ELASTIC_HALVINGS = 1
ALL_ANALYSES = (RIGID,) + ELASTIC
# Stages in the order they are solved: (theory, analyses, collectives, variants). A variant is
# "nominal" or an unknown (both ends of its range). Linear theory first for the unknowns that
# keep the elastic tables consistent (the Lock number scales every stiffness; C_m0 reaches the
# torsion equations), the rigid blade with dynamic stall and the
# identified ONERA set (4 branches), quasisteady stall for the nominal rotor and the stall-angle
# shift (hypothesis 1 on the elastic analyses), then the polar radius of gyration (its effect on
# the G band was measured separately, scripts/assumption_h2.py) and the rest, the quasisteady
# stage before the remaining rigid dynamic-stall branches: on this grid no statement reads the
# rigid dynamic-stall curve alone (24 needs two points in mu 0.25..0.4), while statements 17-23
# read the quasisteady curves of every analysis. The hinge offset, the lag
# structural damping and the hinge sequence belong to the rigid blade only (the rigid study).
# Gap points: the coarse grid leaves one point in windows that statements 24 (0.25..0.4, per
# window trend words), 41 (0.25..0.35) and 42 (0.35..0.55) read, so they were "not computed" on
# it. A gap task solves the branch again along GAP_PATH (the coarse grid's steps up to 0.4, the
# new points between) and keeps only the GAP_MUS rows, which join the branch's coarse rows when
# statements are judged. Stall metrics and tornado bars stay on ELASTIC_MUS, the grid every
# variant has.
GAP = "gap"
GAP_MUS = (0.25, 0.35, 0.4)
GAP_PATH = (0.0, 0.15, 0.25, 0.3, 0.35, 0.4)
# The elastic joint sample: a Latin hypercube over the unknowns the elastic analyses see (the
# stall shift too, so that a later stall-theory stage can reuse the same rotors). 4 rotors: one
# rotor costs about 5 min with linear theory on one worker (the wall-time table of
# docs/assumptions.md), so the stage fits in 20 min; the seed is the default study's.
JOINT = "joint sample"
ELASTIC_JOINT_NAMES = ("lock_number", "cd0", "stall_angle_shift_deg", "cl0", "cm0", "polar_gyration_per_chord")
ELASTIC_JOINT_SAMPLES, ELASTIC_JOINT_SEED = 4, 15
ELASTIC_SCHEDULE = (
    ("linear", ALL_ANALYSES, (0.0, 3.0), ("nominal", "lock_number", "cm0")),
    ("dynamic-stall", (RIGID,), (0.0,), ("nominal", "onera_set")),
    ("quasisteady", ALL_ANALYSES, (0.0, 3.0), ("nominal", "stall_angle_shift_deg")),
    ("linear", ALL_ANALYSES, (0.0, 3.0), ("polar_gyration_per_chord", "cl0", "cd0")),
    ("quasisteady", ALL_ANALYSES, (0.0, 3.0), ("lock_number", "cm0", "polar_gyration_per_chord", "cl0", "cd0")),
    ("dynamic-stall", (RIGID,), (0.0,), ("stall_angle_shift_deg", "lock_number")),
    ("dynamic-stall", (RIGID,), (3.0,), ("nominal", "onera_set", "stall_angle_shift_deg", "lock_number")),
    # flap-lag-torsion with G = 0.63 (statement 15 compares it with the modified model; on linear
    # theory alone, since a statement that needs every theory close fails on any one of them)
    ("linear", ("flt-G0.63",), (0.0, 3.0), ("nominal", "lock_number", "cm0", "polar_gyration_per_chord", "cl0",
                                            "cd0")),
    # dynamic stall on the elastic analyses (statements 24-46 read these curves), the unknowns
    # that act on it most first: statements 32-36 read flt-G1 at theta0 = 0 and no other
    # elastic dynamic-stall branch
    ("dynamic-stall", ("flt-G1",), (0.0,), ("nominal", "onera_set", "stall_angle_shift_deg", "lock_number")),
    ("dynamic-stall", ELASTIC, (0.0, 3.0), ("nominal",)),
    # a joint sample of the elastic unknowns with linear theory (the one-at-a-time ends above
    # cannot show a flip that needs two unknowns to move together)
    ("linear", ALL_ANALYSES, (0.0, 3.0), (JOINT,)),
    # gap points (GAP_MUS, a fifth element GAP) of the nominal rotor's branches (the linear ones
    # too: statements 32, 33, 39, 40 compare linear with stall theory in such windows): with them the nominal verdicts on the coarse grid
    # can be set beside docs/correlation.md's (windows that end or start at 0.25, 0.35 or 0.4
    # hold too few coarse points: statements 24, 25, 30, 32, 41, 42, 46 among them)
    ("dynamic-stall", ALL_ANALYSES, (0.0, 3.0), ("nominal",), GAP),
    ("quasisteady", ALL_ANALYSES, (0.0, 3.0), ("nominal",), GAP),
    ("linear", ALL_ANALYSES, (0.0, 3.0), ("nominal",), GAP),
    ("dynamic-stall", ELASTIC, (0.0, 3.0), ("onera_set", "stall_angle_shift_deg", "lock_number")),
    # then the gap points of the variants, dynamic stall first
    ("dynamic-stall", ALL_ANALYSES, (0.0, 3.0), ("onera_set", "stall_angle_shift_deg", "lock_number"), GAP),
    ("quasisteady", ALL_ANALYSES, (0.0, 3.0), ("stall_angle_shift_deg", "lock_number", "cm0",
                                               "polar_gyration_per_chord", "cl0", "cd0"), GAP),
    ("linear", ALL_ANALYSES, (0.0, 3.0), ("lock_number", "cm0", "polar_gyration_per_chord", "cl0", "cd0"), GAP),
)
# Unknowns that act on some theories only: the table deformation (stall-angle shift) reaches the
# stall theories, the ONERA set dynamic stall; such a variant's other branches are the nominal
# rotor's by construction, so they are not solved again but taken from the nominal rotor when
# its statements are judged (a statement comparing linear with stall theory then has both).
ACTS_ON = {"stall_angle_shift_deg": ("quasisteady", "dynamic-stall"), "onera_set": ("dynamic-stall",)}
ELASTIC_UNKNOWNS = ("lock_number", "cd0", "stall_angle_shift_deg", "cl0", "cm0", "polar_gyration_per_chord",
                    "onera_set")


def with_nominal_branches(rows, plan):
    """{variant id: rows} for judging: a variant of an ACTS_ON unknown gets the nominal rotor's
    branches of the theories the unknown does not act on (those it lacks)."""
    out = dict(rows)
    for vid, _values, oat in plan:
        if oat is None or oat[0] not in ACTS_ON or vid not in rows:
            continue
        have = {(r["analysis"], r["aero"], float(r["theta0_deg"])) for r in rows[vid]}
        out[vid] = rows[vid] + [r for r in rows.get("nominal", []) if r["aero"] not in ACTS_ON[oat[0]]
                                and (r["analysis"], r["aero"], float(r["theta0_deg"])) not in have]
    return out


def _vid(name, end):
    return f"oat_{name}={end:g}" if not isinstance(end, str) else f"oat_{name}={end}"


def parse_stages(text):
    """Stage numbers (1-based, ELASTIC_SCHEDULE order) from "3,1,12-14"; the order given is the
    order solved. Bad input raises CasrotorError naming the entry."""
    stages = []
    for item in filter(None, (t.strip() for t in text.split(","))):
        lo, _, hi = item.partition("-")
        try:
            numbers = range(int(lo), int(hi or lo) + 1)
        except ValueError:
            raise CasrotorError(f"--stages: {item!r} is not a stage number or range (e.g. 3,1,12-14)") from None
        for n in numbers:
            if not 1 <= n <= len(ELASTIC_SCHEDULE):
                raise CasrotorError(f"--stages: stage {n} does not exist (1..{len(ELASTIC_SCHEDULE)}; --list-stages)")
            if n not in stages:
                stages.append(n)
    if not stages:
        raise CasrotorError("--stages: no stage named")
    return stages


def stage_label(stage):
    """One line naming an ELASTIC_SCHEDULE stage: theory, analyses, collectives, variants, gap."""
    aero, analyses, collectives, names = stage[:4]
    where = "all five" if tuple(analyses) == ALL_ANALYSES else ("the elastic four" if tuple(analyses) == ELASTIC
                                                                 else ", ".join(analyses))
    return (f"{aero}; {where}; theta0 {', '.join(f'{t:g}' for t in collectives)}; {', '.join(names)}"
            + ("; gap points" if stage[4:5] == (GAP,) else ""))


def elastic_plan(rotor, stages=None):
    """(plan, tasks) of the elastic study: plan [(variant id, values, (unknown, value) or None)],
    tasks in ELASTIC_SCHEDULE order, or in the order of ``stages`` (1-based stage numbers) when
    given, each (variant id, values, aero, theta0, mus, intervals, analysis[, GAP])."""
    nominal = nominal_values(rotor)
    plan, seen, tasks, queued = [], set(), [], set()
    for stage in (ELASTIC_SCHEDULE[n - 1] for n in stages) if stages else ELASTIC_SCHEDULE:
        aero, analyses, collectives, names = stage[:4]
        gap = stage[4:5] == (GAP,)
        mus, tag = (GAP_PATH, (GAP,)) if gap else (ELASTIC_MUS, ())
        for name in names:
            if name == "nominal":
                variants = [("nominal", {}, None)]
            elif name == JOINT:
                variants = [(f"elhs_{i:03d}", v, None) for i, v in enumerate(
                    latin_hypercube(ELASTIC_JOINT_SAMPLES, ELASTIC_JOINT_SEED, names=ELASTIC_JOINT_NAMES))]
            else:
                variants = [(_vid(name, end), {name: end}, (name, end)) for end in unknown(name).ends
                            if end != nominal[name]]
            for vid, values, oat in variants:
                if vid not in seen:
                    seen.add(vid)
                    plan.append((vid, values, oat))
                for analysis in analyses:
                    for th in collectives:
                        if (vid, aero, th, analysis, gap) not in queued:  # a later stage may repeat a branch
                            queued.add((vid, aero, th, analysis, gap))
                            tasks.append((vid, values, aero, th, mus, ELASTIC_INTERVALS[aero], analysis) + tag)
    return plan, tasks


def variant_plan(rotor, samples, seed):
    """[(variant id, values, oat (unknown, value) or None)]: nominal, one-at-a-time ends, sample."""
    nominal = nominal_values(rotor)
    plan = [("nominal", {}, None)]
    for name in RIGID_STUDY:
        for end in unknown(name).ends:
            if end != nominal[name]:
                plan.append((f"oat_{name}={end:g}" if not isinstance(end, str) else f"oat_{name}={end}",
                             {name: end}, (name, end)))
    for i, v in enumerate(latin_hypercube(samples, seed) if samples else []):
        plan.append((f"lhs_{i:03d}", v, None))
    return plan


def solve_task(task):
    """One variant branch (worker process): (variant id, rows, wall time [s], CPU time [s] of the
    worker: its own process time, which other sessions' load on the cores does not inflate the
    way it inflates the wall time)."""
    from casrotor.design.variants import make_variant
    from casrotor.rotor import load_rotor
    vid, values, aero, th, mus, intervals = task[:6]
    analysis = task[6] if len(task) > 6 else RIGID
    budget = {"max_iter": ELASTIC_MAX_ITER.get(aero), "max_halvings": ELASTIC_HALVINGS} if len(task) > 6 else {}
    t0, c0 = time.perf_counter(), time.process_time()
    rows = branch_rows(make_variant(load_rotor(), values), aero, th, mus, intervals, analysis=analysis, **budget)
    if task[7:8] == (GAP,):  # only the new points; the others are the coarse branch's
        rows = [r for r in rows if _on_grid(r["mu"], GAP_MUS)]
    return vid, rows, time.perf_counter() - t0, time.process_time() - c0


def _on_grid(mu, grid) -> bool:
    return any(abs(float(mu) - m) < 1e-9 for m in grid)


def _task_file(out, vid, aero, th, analysis=RIGID, tag=""):
    mid = "" if analysis == RIGID else f"{analysis}__"
    end = f"__{tag}" if tag else ""
    return os.path.join(out, "tasks", f"{vid}__{mid}{aero}__{th:g}{end}.json".replace("/", "_"))


def _task_path(out, t):
    return _task_file(out, t[0], t[2], t[3], t[6] if len(t) > 6 else RIGID, t[7] if len(t) > 7 else "")


def run_tasks(tasks, out, workers, resume, log, judge_only=False):
    """Solve every task not already in out/tasks (with --resume; with judge_only none, the
    missing ones stay missing); ({variant id: rows}, {task file: wall time [s]}, {task file: CPU
    time [s]}, the last only for branches whose file records it)."""
    rows, todo, walls, cpus = {}, [], {}, {}
    for t in tasks:
        path = _task_path(out, t)
        if (resume or judge_only) and os.path.isfile(path):
            with open(path) as f:
                rec = json.load(f)
            rows.setdefault(t[0], []).extend(rec["rows"])
            walls[os.path.basename(path)] = rec["wall_time_s"]
            if "cpu_time_s" in rec:
                cpus[os.path.basename(path)] = rec["cpu_time_s"]
        elif not judge_only:
            todo.append(t)
    log(f"{len(walls)} branches reused, {len(todo)} to solve on {workers} worker(s), "
        f"{len(tasks) - len(walls) - len(todo)} missing")
    done = 0

    def save(i, result):  # each branch on disk as it finishes, so --resume loses none of them
        nonlocal done
        t, (vid, r, wall, cpu) = todo[i], result
        path = _task_path(out, t)
        with interrupts.critical():  # a signal waits until the file is whole
            # written whole or not at all (a killed process leaves no truncated file for --resume)
            # (json.dumps, not casrotor.io.write_json: the rows keep the format --resume and the
            # earlier sessions' files share)
            write_text(path, json.dumps({"task": [t[0], t[1], t[2], t[3]] + list(t[6:8]), "rows": r,
                                         "wall_time_s": wall, "cpu_time_s": cpu}))
        rows.setdefault(vid, []).extend(r)
        walls[os.path.basename(path)] = wall
        cpus[os.path.basename(path)] = cpu
        done += 1
        log(f"  [{done}/{len(todo)}] {vid} {t[6] if len(t) > 6 else RIGID} {t[2]} theta0={t[3]:g}"
            f"{' gap points' if t[7:8] == (GAP,) else ''}: {wall:.0f} s ({cpu:.0f} s CPU)")

    ProcessExecutor(workers, max_tasks_per_worker=TASKS_PER_WORKER).run(solve_task, todo, on_result=save)
    return rows, walls, cpus


def exact_tornado(rotor, aeros, intervals, log):
    """{(aero, theta0, mu): {name: d sigma / d value}} from casrotor.design.sensitivity."""
    from casrotor.blade.spec import BladeSpec
    from casrotor.design.sensitivity import sensitivity_point
    from casrotor.periodic.collocation import Collocation
    from casrotor.rotor.operating import OperatingPoint
    out = {}
    for aero in aeros:
        for th in (0.0, 3.0):
            for mu in TORNADO_MUS:
                op = OperatingPoint.from_degrees(mu=mu, alpha_s_deg=16.0, theta0_deg=th, coupling=0.0, G=0.0)
                try:
                    s = sensitivity_point(rotor, op, EXACT[aero], BladeSpec("rigid-flap-lag", aero),
                                          method=Collocation(intervals=intervals, degree=4))
                    out[(aero, th, mu)] = dict(s.lag_mode.d_damping)
                except Exception as exc:  # noqa: BLE001 - a missing bar is reported, not fatal
                    log(f"  sensitivity {aero} theta0={th:g} mu={mu:g} failed: {exc}")
    return out


def tornado_rows(rows, plan, nominal_rows, exact, aeros, mus, analyses=(RIGID,)):
    """Rows: unknown, end value, analysis, aero, theta0, mu, d sigma (direct) and the
    exact-sensitivity prediction d sigma/dx (x_end - x_nominal) where available (rigid blade);
    a branch not solved on the variant gives no row."""
    from casrotor.rotor import load_rotor
    nominal = nominal_values(load_rotor())
    out = []
    for vid, values, oat in plan:
        if oat is None:
            continue
        name, end = oat
        for analysis in analyses:
            for aero in aeros:
                for th in (0.0, 3.0):
                    for mu in mus:
                        if not any(r["analysis"] == analysis and r["aero"] == aero and float(r["theta0_deg"]) == th
                                   for r in rows.get(vid, [])):
                            continue
                        s0 = damping_at(nominal_rows, aero, th, mu, analysis)
                        s1 = damping_at(rows[vid], aero, th, mu, analysis)
                        lin = math.nan
                        g = exact.get((aero, th, mu), {}) if analysis == RIGID else {}
                        if name in g and not isinstance(end, str):
                            lin = g[name] * (end - nominal[name])
                        out.append({"unknown": name, "value": end, "analysis": analysis, "aero": aero,
                                    "theta0_deg": th, "mu": mu, "d_damping_per_s": s1 - s0,
                                    "linear_prediction_per_s": lin,
                                    "tracking_flagged": _flagged(nominal_rows, analysis, aero, th, mu)
                                    or _flagged(rows[vid], analysis, aero, th, mu)})
    return out


def elastic_tornado_mus(rows, plan):
    """The mu of the elastic study's tornado panels: the issue's TORNADO_MUS (0, 0.25, 0.4, 0.55)
    once every one-at-a-time variant's branches of the five analyses carry the gap points there
    (GAP_MUS, the gap stages), else the coarse grid's nearest (0, 0.3, 0.45, 0.55)."""
    def has(rs, key, mu):
        return any((r["analysis"], r["aero"], float(r["theta0_deg"])) == key and abs(float(r["mu"]) - mu) < 1e-9
                   for r in rs)
    for vid, _values, oat in plan:
        if oat is None:
            continue
        rs = rows.get(vid, [])
        for key in {(r["analysis"], r["aero"], float(r["theta0_deg"])) for r in rs if r["analysis"] in ALL_ANALYSES}:
            if not (has(rs, key, 0.25) and has(rs, key, 0.4)):
                return [m for m in ELASTIC_MUS if m != 0.15]
    return list(TORNADO_MUS)


def _flagged(rows, analysis, aero, th, mu):
    """True if the continuation flagged its lag-mode tracking at this point (a mode switch or
    split pair: a bar there is not a sensitivity)."""
    return any(r["analysis"] == analysis and r["aero"] == aero and float(r["theta0_deg"]) == th
               and abs(float(r["mu"]) - mu) < 1e-9 and r["label"] == "lag-1" and r.get("tracking", "ok") != "ok"
               for r in rows)


def tornado_plot(trows, aero, path, analysis=RIGID, mus=TORNADO_MUS):
    """One figure per analysis and theory: a panel per (theta0, mu), per unknown one bar per
    range end (direct solves; first end blue, second orange), crosses at the exact-sensitivity
    predictions; unknowns in one order for the whole figure, largest swing first."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    mine = [r for r in trows if r["aero"] == aero and r.get("analysis", RIGID) == analysis]
    if not mine:
        return
    ths = sorted({float(r["theta0_deg"]) for r in mine})
    mus = [m for m in mus if any(abs(float(r["mu"]) - m) < 1e-9 for r in mine)]
    names = list(dict.fromkeys(r["unknown"] for r in mine))
    swing = {n: np.nanmax([abs(float(r["d_damping_per_s"])) for r in mine if r["unknown"] == n] + [0.0]) for n in names}
    order = sorted(names, key=lambda n: swing[n])
    fig, axes = plt.subplots(len(ths), len(mus), figsize=(4 * len(mus), 3.5 * len(ths)), sharey=True,
                             squeeze=False)
    for i, th in enumerate(ths):
        for j, mu in enumerate(mus):
            ax = axes[i, j]
            sel = [r for r in mine if float(r["theta0_deg"]) == th and abs(float(r["mu"]) - mu) < 1e-9]
            for k, n in enumerate(order):
                ends = [r for r in sel if r["unknown"] == n]
                for e, r in enumerate(ends):
                    d = float(r["d_damping_per_s"])
                    if math.isfinite(d):
                        flagged = str(r.get("tracking_flagged", "False")) == "True"  # hatched: not a sensitivity
                        ax.barh(k + (0.2 if e else -0.2), d, height=0.38, color="C1" if e else "C0",
                                hatch="///" if flagged else None, alpha=0.45 if flagged else 1.0)
                    lin = float(r["linear_prediction_per_s"])
                    if math.isfinite(lin):
                        ax.plot(lin, k + (0.2 if e else -0.2), "kx", ms=5)
            ax.set_yticks(range(len(order)), order, fontsize=7)
            ax.axvline(0.0, color="k", lw=0.5)
            ax.set_title(f"theta0 = {th:g} deg, mu = {mu:g}", fontsize=9)
            ax.set_xlabel("change of lag damping [1/s]", fontsize=8)
    fig.suptitle(f"{analysis}, {aero}: lag damping change from nominal at the range ends (blue: first non-nominal end, "
                 f"orange: second; hatched: lag-mode tracking flagged; x: exact sensitivity times the step)", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def replot(out, figures_dir):
    """Redraw tornado_<theory>.png from out/tornado.csv (no solving)."""
    from casrotor.io import read_csv
    trows = read_csv(os.path.join(out, "tornado.csv"))
    for analysis, aero in sorted({(r.get("analysis", RIGID), r["aero"]) for r in trows}):
        for d in filter(None, (out, figures_dir)):
            tornado_plot(trows, aero, os.path.join(d, tornado_name(analysis, aero)), analysis,
                         sorted({float(r["mu"]) for r in trows}))


def tornado_name(analysis, aero):
    return f"tornado_{aero}.png" if analysis == RIGID else f"tornado_{analysis}_{aero}.png"


def statement_branches(nominal_rows):
    """{statement id: {(analysis, aero, theta0)}} of the curves each criterion reads."""
    from casrotor.seed.curves import curves_from_rows
    from casrotor.seed.statements import SEED_STATEMENTS
    from casrotor.seed.statements.query import CurveQuery
    curves = curves_from_rows(nominal_rows)
    out = {}
    checks = [(str(i), c) for i, (_f, _t, c) in enumerate(SEED_STATEMENTS)] + [(lab, c) for lab, _f, _t, c in RIGID_HALVES]
    for sid, check in checks:
        q = CurveQuery(curves)
        try:
            check(q)
        except Exception:  # noqa: BLE001 - only the curves it touched matter here
            pass
        out[sid] = {(c.analysis, c.aero, float(c.theta0_deg)) for c in q.used}
    return out


def flip_task(task):
    """Bisection of one flip (worker): (sid, unknown, a, b, verdict a, verdict b, evaluations)."""
    from casrotor.design.variants import make_variant
    from casrotor.rotor import load_rotor
    sid, name, x_nom, x_end, v_nom, branches, mus, intervals, steps = task
    rotor, seen = load_rotor(), []
    elastic = isinstance(intervals, dict)

    def evaluate(x):
        variant = make_variant(rotor, {name: x})
        rows = [r for analysis, aero, th in branches
                for r in branch_rows(variant, aero, th, mus, intervals[aero] if elastic else intervals,
                                     analysis=analysis,
                                     **({"max_iter": ELASTIC_MAX_ITER.get(aero), "max_halvings": ELASTIC_HALVINGS}
                                        if elastic else {}))]
        v = judge(rows)[sid][0]
        seen.append((x, v))
        return v
    a, b, va, vb = bisect_flip(evaluate, x_nom, x_end, v_nom, steps)
    return sid, name, a, b, va, vb, seen


def parse_args(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default="assumption_study")
    ap.add_argument("--samples", type=int, default=4, help="Latin-hypercube size of the joint range")
    ap.add_argument("--seed", type=int, default=15)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--intervals", type=int, default=40, help="collocation intervals (degree 4)")
    ap.add_argument("--quick", action="store_true", help="linear theory only, mu = 0, 0.25, 0.4, 0.55")
    ap.add_argument("--bisect-steps", type=int, default=2)
    ap.add_argument("--max-flips", type=int, default=2)
    ap.add_argument("--no-sensitivities", action="store_true")
    ap.add_argument("--exact-theories", default="linear,quasisteady",
                    help="theories whose tornado panels get the exact-sensitivity crosses")
    ap.add_argument("--figures-dir", default=None, help="also write tornado_*.png here (e.g. docs/figures)")
    ap.add_argument("--resume", action="store_true")
    ap.add_argument("--replot", action="store_true", help="only redraw the tornado plots from --out/tornado.csv")
    ap.add_argument("--elastic", action="store_true",
                    help="the five analyses one unknown at a time (ELASTIC_SCHEDULE, coarse mu grid)")
    ap.add_argument("--judge-only", action="store_true",
                    help="solve nothing: judge the branches already in --out/tasks")
    ap.add_argument("--bisect-statements", default="",
                    help="comma-separated statement ids whose flips are bisected (default: the first --max-flips)")
    ap.add_argument("--bisect", action="store_true",
                    help="with --judge-only: still bisect the flips found (this solves branches)")
    ap.add_argument("--bisect-grid", choices=("coarse", GAP), default="coarse",
                    help="with --elastic: bisect the flips of the coarse-grid verdicts, or of the verdicts with the gap "
                         "points (each evaluation then solves mu = 0, 0.15, 0.25, 0.3, 0.35, 0.4, 0.45, 0.55)")
    ap.add_argument("--stages", default="",
                    help="with --elastic: solve only these stages, in this order (e.g. 1,3,10,12-14); "
                         "--judge-only still judges every branch on disk")
    ap.add_argument("--list-stages", action="store_true",
                    help="print the elastic schedule's stages with their branch counts and exit")
    return ap.parse_args(argv)


def write_variants(out, plan, rows, verdicts, rotor, names=RIGID_STUDY, analyses=(RIGID,), grid=None, fine_rows=None):
    """variants.csv: each variant's values, stall metrics (on ``grid`` only, when given: the grid
    every variant has; with ``fine_rows`` also "gap_"-prefixed metrics on the grid with the gap
    points, for the collectives whose quasisteady branch has them, NaN elsewhere) and statement
    verdicts."""
    vrows = []
    for vid, values, _ in plan:
        full = dict(nominal_values(rotor)) | values
        rec = {"variant": vid} | {n: full[n] for n in names}
        coarse = [r for r in rows.get(vid, []) if grid is None or _on_grid(r["mu"], grid)]
        for analysis in analyses:
            rec |= stall_metrics(coarse, analysis)
        if fine_rows is not None:  # the same metrics with the gap points, where the variant has them
            fine = fine_rows.get(vid, [])
            for analysis in analyses:
                have = {float(r["theta0_deg"]) for r in fine if r["analysis"] == analysis and r["aero"] == "quasisteady"
                        and _on_grid(r["mu"], GAP_MUS)}
                rec |= {f"gap_{k}": (v if float(k.rsplit("_", 1)[1]) in have else math.nan)
                        for k, v in stall_metrics(fine, analysis).items()}
        rec |= {f"s{sid}": v for sid, (v, _e) in verdicts[vid].items()}
        vrows.append(rec)
    write_csv(os.path.join(out, "variants.csv"), vrows, list(vrows[0]))


def bisect_flips(args, rob, verdicts, rows, rotor, mus, log):
    """Bisect up to --max-flips continuous one-at-a-time flips between the nominal value and the
    flipping end (rigid branches the statement reads only); writes flips.csv."""
    used = statement_branches(rows["nominal"])
    nominal = nominal_values(rotor)
    only = set(filter(None, args.bisect_statements.split(",")))
    flips = [(sid, u, val, verdicts["nominal"][sid][0]) for sid, r in rob.items() for u, val, _ in r["flips"]
             if not unknown(u).discrete and (not only or sid in only)][: args.max_flips]
    intervals = ELASTIC_INTERVALS if args.elastic else args.intervals
    ftasks = [(sid, u, nominal[u], val, vn, sorted(used[sid]), mus, intervals, args.bisect_steps)
              for sid, u, val, vn in flips]
    frows = []
    if ftasks:
        log(f"bisecting {len(ftasks)} flip(s)")
        for sid, u, a, b, va, vb, seen in ProcessExecutor(args.workers).run(flip_task, ftasks):
            branches = next(t[5] for t in ftasks if t[0] == sid and t[1] == u)
            frows.append({"statement": sid, "unknown": u, "nominal_side": a, "flipped_side": b,
                          "verdict_nominal_side": va, "verdict_flipped_side": vb or "",
                          "evaluations": "; ".join(f"{x:.6g}:{v}" for x, v in seen),
                          "branches": "; ".join(f"{an}/{aero}/{th:g}" for an, aero, th in branches)})
    write_csv(os.path.join(args.out, "flips.csv"), frows,
              list(frows[0]) if frows else ["statement", "unknown", "nominal_side", "flipped_side"])


def wall_table(walls):
    """{"<analysis> <theory> theta0=<th>": {n, mean, min, max} [s]} from {task file: wall time}."""
    groups = {}
    for name, wall in walls.items():
        stem, gap = (name[:-5][: -len(GAP) - 2], f" {GAP}") if name[:-5].endswith(f"__{GAP}") else (name[:-5], "")
        parts = stem.split("__")[1:]  # [analysis,] aero, theta0
        key = " ".join(([RIGID] if len(parts) == 2 else []) + parts[:-1]) + f" theta0={parts[-1]}{gap}"
        groups.setdefault(key, []).append(float(wall))
    return {k: {"n": len(v), "mean": float(np.mean(v)), "min": float(np.min(v)), "max": float(np.max(v))}
            for k, v in sorted(groups.items())}


def write_robustness(out, rob, verdicts, name="robustness.csv"):
    rrows = [{"statement": sid, "nominal": verdicts["nominal"][sid][0], "robustness": r["verdict"],
              "counts": "; ".join(f"{k}: {n}" for k, n in sorted(r["counts"].items())),
              "flips": "; ".join(f"{u}={val:g}" if not isinstance(val, str) else f"{u}={val}"
                                 for u, val, _ in r["flips"])} for sid, r in rob.items()]
    write_csv(os.path.join(out, name), rrows, list(rrows[0]))


def write_gap_robustness(out, rows, plan, oat, missing):
    """robustness_gap.csv (and each rotor's verdicts, variants_gap.csv): the verdicts on the
    coarse grid plus the gap points (GAP_MUS), over the rotors that have gap points (the nominal rotor first; a variant once its gap stages
    ran), beside robustness.csv's coarse-grid verdicts over every rotor. With the gap points
    the nominal verdicts can be set beside docs/correlation.md's 0.05-grid ones."""
    with_gap = {vid for vid, rs in rows.items() if any(_on_grid(r["mu"], GAP_MUS) for r in rs)}
    if "nominal" not in with_gap:
        return None
    sub = [p for p in plan if p[0] in with_gap]
    judged = with_nominal_branches({vid: rows[vid] for vid in with_gap}, sub)
    verdicts = {vid: judge(judged[vid]) for vid, _, _ in sub}
    rob = robustness(verdicts, {v: o for v, o in oat.items() if v in with_gap}, verdicts["nominal"], missing)
    write_robustness(out, rob, verdicts, "robustness_gap.csv")
    vrows = [{"variant": vid} | {f"s{sid}": v for sid, (v, _e) in verdicts[vid].items()} for vid, _, _ in sub]
    write_csv(os.path.join(out, "variants_gap.csv"), vrows, list(vrows[0]))
    return rob, verdicts


def main(argv=None):
    """Run the study; 0 when done, 130/143 when stopped by SIGINT/SIGTERM (the branches finished
    by then are on disk, and --resume reuses them)."""
    args = parse_args(argv)
    # SIGTERM's default action would kill this process and leave its workers solving; the
    # handlers record the signal, the executor terminates the workers (casrotor.interrupts)
    interrupts.install(hard_exit_after=1.0 if argv is None else None)
    try:
        return study(args)
    except CasrotorError as exc:  # bad input (e.g. --workers 0): one line, its exit code
        print(f"assumption_study: error: {exc}", file=sys.stderr)
        return exc.exit_code
    except KeyboardInterrupt:
        if argv is None:
            interrupts.finish(interrupts.exit_code())
        interrupts.report()
        return interrupts.exit_code()


def study(args):
    """The study of the parsed ``args`` (module docstring)."""
    if args.replot:
        replot(args.out, args.figures_dir)
        return 0
    from casrotor.rotor import load_rotor
    stages = parse_stages(args.stages) if args.stages else None
    if stages and not args.elastic:
        raise CasrotorError("--stages selects stages of the elastic schedule: give --elastic too")
    if args.bisect_grid == GAP and not args.elastic:
        raise CasrotorError("--bisect-grid gap bisects the elastic study's flips: give --elastic too")
    if args.list_stages:
        rotor = load_rotor()
        for n, stage in enumerate(ELASTIC_SCHEDULE, 1):
            print(f"{n:2d}  {len(elastic_plan(rotor, [n])[1]):3d} branches  {stage_label(stage)}")
        return 0
    t_start = time.perf_counter()
    log = lambda msg: print(msg, file=sys.stderr, flush=True)  # noqa: E731
    os.makedirs(os.path.join(args.out, "tasks"), exist_ok=True)
    if args.figures_dir:  # made now, not found missing after hours of solving
        os.makedirs(args.figures_dir, exist_ok=True)
    rotor = load_rotor()
    mus = TORNADO_MUS if args.quick else SEED_MUS
    branches = [b for b in BRANCHES if b[0] == "linear"] if args.quick else list(BRANCHES)
    aeros = sorted({a for a, _ in branches})
    plan = variant_plan(rotor, args.samples, args.seed)
    tasks = [(vid, values, aero, th, mus, args.intervals) for vid, values, _ in plan for aero, th in branches]
    analyses, names, missing = (RIGID,), RIGID_STUDY, "not computed on the rigid blade"
    tmus = [m for m in TORNADO_MUS if m in mus]
    if args.elastic:
        plan, tasks = elastic_plan(rotor, None if args.judge_only else stages)
        mus, aeros = ELASTIC_MUS, sorted({t[2] for t in tasks})
        analyses, names, missing = ALL_ANALYSES, ELASTIC_UNKNOWNS, "not computed in this study"
    rows, walls, cpus = run_tasks(tasks, args.out, args.workers, args.resume, log, args.judge_only)
    if args.elastic:
        tmus = elastic_tornado_mus(rows, plan)
    t_branches = time.perf_counter() - t_start
    plan = [p for p in plan if p[0] in rows]  # --judge-only: variants with at least one branch
    if args.elastic:  # robustness on the coarse grid every variant has; gap points apart below
        coarse = {vid: [r for r in rs if _on_grid(r["mu"], ELASTIC_MUS)] for vid, rs in rows.items()}
        judged = with_nominal_branches(coarse, plan)
    else:
        judged = rows
    verdicts = {vid: judge(judged[vid]) for vid, _, _ in plan}
    oat = {vid: o for vid, _, o in plan if o is not None}
    rob = robustness(verdicts, oat, verdicts["nominal"], missing)
    wanted = [a for a in aeros if a in args.exact_theories.split(",")]
    exact = {} if args.no_sensitivities or args.elastic else exact_tornado(rotor, wanted, args.intervals, log)
    trows = tornado_rows(rows, plan, rows["nominal"], exact, aeros, tmus, analyses)
    write_csv(os.path.join(args.out, "tornado.csv"), trows, list(trows[0]) if trows else ["unknown"])
    for analysis in analyses:
        for aero in aeros:
            for d in filter(None, (args.out, args.figures_dir)):
                tornado_plot(trows, aero, os.path.join(d, tornado_name(analysis, aero)), analysis, tmus)
    write_variants(args.out, plan, judged, verdicts, rotor, names, analyses if args.elastic else (RIGID,),
                   ELASTIC_MUS if args.elastic else None, with_nominal_branches(rows, plan) if args.elastic else None)
    write_robustness(args.out, rob, verdicts)
    if args.elastic:
        gap_judged = write_gap_robustness(args.out, rows, plan, oat, missing)
    if args.judge_only and not args.bisect:
        write_csv(os.path.join(args.out, "flips.csv"), [], ["statement", "unknown", "nominal_side", "flipped_side"])
    else:
        if args.elastic and args.bisect_grid == GAP:
            if gap_judged is None:
                raise CasrotorError("--bisect-grid gap: no gap points on disk (the gap stages have not run)")
            # the flips of the gap-grid verdicts, each evaluation one continuation over the
            # coarse grid and the gap points together
            bisect_flips(args, *gap_judged, rows, rotor, tuple(sorted(set(ELASTIC_MUS) | set(GAP_MUS))), log)
        else:
            bisect_flips(args, rob, verdicts, rows, rotor, mus, log)
    summary = {"variants": len(plan), "branches": len(tasks), "branches_on_disk": len(walls),
               "branch_wall_s": t_branches, "total_wall_s": time.perf_counter() - t_start,
               "samples": args.samples, "seed": args.seed, "intervals": ELASTIC_INTERVALS if args.elastic else args.intervals,
               "quick": args.quick, "elastic": args.elastic, "workers": args.workers,
               "branch_wall_time_s": wall_table(walls),
               # CPU seconds of the branches that record it (files written since it is recorded)
               "branches_with_cpu_time": len(cpus), "branch_cpu_s": float(sum(cpus.values())),
               "branch_cpu_time_s": wall_table(cpus)}
    with open(os.path.join(args.out, "summary.json"), "w") as f:
        json.dump(summary, f, indent=1)
    log(f"done: {summary}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

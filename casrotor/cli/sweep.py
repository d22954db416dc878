"""``casrotor sweep``: lag damping along advance ratio by continuation, one branch per collective,
resumable, to sweep.csv (casrotor.sweep.store) and lag_damping.png.

    casrotor sweep [ROTOR] --mu 0:0.55:0.05 --theta0 0,3 --alpha-s 16 --out results [--resume]
    casrotor sweep --rotor-level --inflow dynamic [--blades N] [--frame F] ...   # the whole rotor

With --rotor-level (or --inflow dynamic) every point is the whole rotor (casrotor.sweep.
rotor_branch): sweep.csv has one row per rotor mode with its fixed-frame name in ``label``
("lag-1 regressing", ...), the rotating- and fixed-frame frequencies, and inflow_orbit.csv the
inflow states' periodic orbit of every point (dynamic inflow).

Exit status: 0, 3 when some points did not converge (NaN in the CSV); 2 bad input.
"""

from __future__ import annotations

import os
import sys

from casrotor.cli import applicable, options, paths, rotor_level


def register(subparsers) -> None:
    """Add the ``sweep`` sub-command."""
    sw = subparsers.add_parser("sweep", help="lag damping along advance ratio (continuation)")
    options.add_point_options(sw, sweep=True)
    sw.add_argument("--out", default="results", help="output folder (created if missing)")
    sw.add_argument("--no-progress", action="store_true", help="no progress bar on stderr")
    sw.add_argument("--resume", action="store_true", help="continue an interrupted sweep in --out")
    sw.add_argument("--overwrite", action="store_true", help="replace a sweep already in --out")
    rotor_level.add_rotor_level_arguments(sw)
    sw.set_defaults(func=run)


def settings(args, rotor) -> dict:
    """What makes two sweeps the same (SweepStore refuses to resume or mix a different one)."""
    from casrotor import __version__
    from casrotor.sweep.store import file_digest
    # hinge_sequence only when given, so folders written before the option existed still resume
    extra = {"hinge_sequence": args.hinge_sequence} if args.hinge_sequence else {}
    mesh = options.spanwise_mesh(args)
    if rotor_level.wants_rotor_level(args):  # only then, so single-blade folders still resume
        extra |= {"rotor_level": True, "inflow": args.inflow, "blades": args.blades or rotor.geometry.n_blades,
                  "frame": args.frame}
    return extra | {"rotor": rotor.name, "rotor_file_sha256": file_digest(rotor.source) if rotor.source else "",
            "structure": args.structure, "aero": args.aero, "G": args.G, "alpha_s_deg": args.alpha_s,
            "coupling": args.coupling, "mu": sorted(set(args.mu)), "theta0_deg": list(args.theta0),
            "method": args.method, "intervals": args.intervals, "degree": args.degree,
            "scheme": args.scheme, "segments": args.segments, "elements": mesh.elements,
            "gauss_points": mesh.points,
            "casrotor": __version__}


def validate(args) -> None:
    """Refusals before the rotor is loaded: options that do not apply, --resume with
    --overwrite, an --out that cannot be written (the values' ranges: the argument types)."""
    applicable.check_point_options(args)
    rotor_level.check_rotor_level_options(args)
    applicable.exclusive(args, "resume", "overwrite", "--resume continues the sweep in --out, "
                         "--overwrite replaces it; choose one")
    paths.output_folder(args.out, "--out")


def run(args) -> int:
    from tqdm import tqdm

    from casrotor.plots.sweep import plot_lag_damping_rows
    from casrotor.sweep.continuation import Branch, continuation, point_rows
    from casrotor.sweep.store import SweepStore
    validate(args)
    rotor = options.load(args)
    # each point once: "--mu 0.1,0.1,0" asks for two points, not three solves (the argument
    # types drop repeats too; this keeps the library-side run() honest on its own)
    mus = sorted(set(args.mu))
    args.theta0 = list(dict.fromkeys(args.theta0))
    blade = options.blade_spec(args)
    columns = {}
    if rotor_level.wants_rotor_level(args):
        from casrotor.sweep.rotor_branch import INFLOW_ORBIT_COLUMNS, ROTOR_COLUMNS
        columns = {"point_columns": ROTOR_COLUMNS,
                   "side_columns": INFLOW_ORBIT_COLUMNS if args.inflow == "dynamic" else None}
    store = SweepStore(args.out, settings(args, rotor), resume=args.resume, overwrite=args.overwrite, **columns)
    if rotor_level.wants_rotor_level(args):
        return _run_rotor_level(args, rotor, mus, blade, store)
    total = len(mus) * len(args.theta0)
    with tqdm(total=total, disable=args.no_progress, desc="sweep", unit="pt") as bar:
        for key, theta0, remaining, guess, last in _pending_branches(args, store, mus, bar):
            base = options.operating_point(args, remaining[0], theta0)

            def save(pt, key=key, base=base):
                br = Branch("mu", base, blade)
                store.record(key, pt.value, point_rows(br, pt), pt.result.orbit if pt.result else None)

            continuation(rotor, base, "mu", remaining, blade=blade, method=options.method(args),
                         progress=bar.update, guess=guess, last_value=last, on_point=save)
    plot_lag_damping_rows(store.rows, os.path.join(args.out, "lag_damping.png"),
                          title=f"{args.structure}, {args.aero}, alpha_s = {args.alpha_s:g} deg")
    return _report(args, store.rows)


def _pending_branches(args, store, mus, bar):
    """Per collective of ``args.theta0`` with points still to solve (--resume skips the finished
    ones, counted on ``bar``): (key, theta0, remaining mu values, warm-start orbit, its mu)."""
    for theta0 in args.theta0:
        key = f"theta0={theta0:g}"
        done = store.finished(key)
        remaining = [m for m in mus if m not in done]
        bar.update(len(mus) - len(remaining))
        if remaining:
            guess, last = store.warm_start(key)
            yield key, theta0, remaining, guess, last


def _run_rotor_level(args, rotor, mus, blade, store) -> int:
    """The rotor-level sweep: per collective, a branch of casrotor.sweep.rotor_branch, each
    point saved with its rows and the inflow orbit; one line of lag-1 damping per collective
    and fixed-frame lag mode."""
    from tqdm import tqdm

    from casrotor.sweep.rotor_branch import RotorSettings, inflow_orbit_rows, rotor_continuation, rotor_point_rows
    settings = RotorSettings(args.blades or rotor.geometry.n_blades, args.inflow, args.frame)
    with tqdm(total=len(mus) * len(args.theta0), disable=args.no_progress, desc="sweep", unit="pt") as bar:
        # guess: the blade orbit that started the last rotor point
        for key, theta0, remaining, guess, last in _pending_branches(args, store, mus, bar):
            base = options.operating_point(args, remaining[0], theta0)

            def save(pt, key=key, base=base):
                store.record(key, pt.value, rotor_point_rows(base, "mu", blade, settings, pt),
                             pt.blade.result.orbit if pt.blade.result else None,
                             side_rows=inflow_orbit_rows(base, "mu", pt))

            rotor_continuation(rotor, base, "mu", remaining, blade=blade, settings=settings,
                               method=options.method(args), guess=guess, last_value=last, on_point=save,
                               progress=bar.update)
    return _report_rotor(args, store.rows)


def _report_rotor(args, rows) -> int:
    """One line per collective and lag-1 rotor mode; exit 3 when any point failed."""
    failed = {(r["theta0_deg"], r["mu"]) for r in rows if str(r["converged"]) in ("False", "false")}
    for theta0 in args.theta0:
        mine = [r for r in rows if abs(float(r["theta0_deg"]) - theta0) < 1e-9]
        for name in sorted({r["label"] for r in mine if str(r["label"]).startswith("lag-1 ")}):
            lag = {float(r["mu"]): float(r["damping_per_s"]) for r in mine if r["label"] == name}
            print(f"theta0 = {theta0:.1f} deg, {name}: damping [1/s] "
                  + " ".join(f"{mu:g}:{lag[mu]:.4f}" for mu in sorted(lag)))
    print(f"wrote {os.path.join(args.out, 'sweep.csv')}"
          + (" and inflow_orbit.csv" if args.inflow == "dynamic" else ""))
    if failed:
        print(f"casrotor: warning: {len(failed)} point(s) did not converge (NaN in the CSV)", file=sys.stderr)
        return 3
    return 0


def _report(args, rows) -> int:
    """One line of lag damping per collective; exit 3 when any point is NaN (not converged)."""
    failed = 0
    for theta0 in args.theta0:
        lag = {float(r["mu"]): float(r["damping_per_s"]) for r in rows
               if r["label"] == "lag-1" and abs(float(r["theta0_deg"]) - theta0) < 1e-9}
        failed += sum(1 for v in lag.values() if v != v)
        print(f"theta0 = {theta0:.1f} deg: lag damping [1/s] " + " ".join(f"{lag[m]:.4f}" for m in sorted(lag)))
    print(f"wrote {os.path.join(args.out, 'sweep.csv')} and lag_damping.png")
    if failed:
        print(f"casrotor: warning: {failed} point(s) did not converge (NaN in the CSV)", file=sys.stderr)
        return 3
    return 0

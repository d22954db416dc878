"""``casrotor figures``: the seed's Figs. 6-10 (lag damping vs advance ratio, five structural
analyses x three aerodynamic theories, theta0 = 0 and 3 deg), CSV, manifest, optional test-data
overlay and correlation.

    casrotor figures --out seed_figures [--quick] [--data measured.csv]
                     [--workers N | --scheduler tcp://host:8786 | --serial]
    casrotor figures --from-csv seed_figures/seed_figures.csv --data measured.csv --out replot
    casrotor figures --rotor-level --inflow dynamic [--blades N] [--frame F] --analyses rigid-flap-lag ...

With --inflow dynamic (or --rotor-level) every branch also solves the whole rotor at each
converged blade point (casrotor.seed.branch): the CSV gains the rows "rotor lag-1 regressing",
... (fixed-frame names; frequency the rotating-frame one), the figures draw them as an extra
curve set, and statements_rotor_<mode>.md judge the seed statements on each rotor lag mode.

Exit status: 0 all points converged, 3 some points did not converge (they are gaps in the
figures and converged=False rows in the CSV), 2 bad input.
"""

from __future__ import annotations

import argparse
import sys

from casrotor.cli import applicable, argtypes, options, paths, rotor_level

# options that only a solving run uses: refused with --from-csv, which re-plots without solving
SOLVE_ONLY = ("scheduler", "workers", "serial", "resume", "jit", "verbose", "no_mesh_check",
              "intervals", "degree")


def _csv_words(allowed):
    """Comma-separated words, each one of ``allowed``, at least one (argparse type)."""
    def parse(text):
        words = tuple(w.strip() for w in text.split(",") if w.strip())
        bad = [w for w in words if w not in allowed]
        if not words or bad:
            raise argparse.ArgumentTypeError(f"expected a comma-separated subset of {', '.join(allowed)}, got {text!r}")
        return words
    parse.__name__ = "list of names"
    return parse


def register(subparsers) -> None:
    """Add the ``figures`` sub-command."""
    from casrotor.seed import ALL_THEORIES, ANALYSIS_BY_KEY
    p = subparsers.add_parser(
        "figures", help="reproduce the seed's Figs. 6-10 (PNG, PDF, CSV, manifest)",
        description="Lag damping vs advance ratio for the five structural analyses and three "
                    "aerodynamic theories of the seed's Figs. 6-10 (alpha_s = 16 deg, R = 0, "
                    "theta0 = 0 and 3 deg), each branch an independent continuation in mu.")
    p.add_argument("--out", default="seed_figures", help="output directory (default: seed_figures)")
    p.add_argument("--quick", action="store_true",
                   help="coarse run: mu 0..0.5 step 0.1, 16x3 collocation, a subset of branches")
    p.add_argument("--data", default=None, metavar="FILE",
                   help="measured points (CSV, see casrotor.seed.testdata) to overlay and correlate (default: none)")
    p.add_argument("--scheduler", default=None, metavar="ADDRESS",
                   help="run the branches on the Dask cluster at ADDRESS (needs 'distributed') (default: local processes)")
    p.add_argument("--workers", type=argtypes.sized("workers"), default=None, metavar="N",
                   help="local worker processes (default: number of CPUs)")
    p.add_argument("--serial", action="store_true", help="run in this process, no workers")
    p.add_argument("--rotor", default=None, help="rotor TOML file or shipped name (default: experimental_rotor)")
    p.add_argument("--analyses", type=_csv_words(tuple(ANALYSIS_BY_KEY)), default=None,
                   help=f"comma-separated subset of {', '.join(ANALYSIS_BY_KEY)} (default: all, or --quick's)")
    p.add_argument("--theories", type=_csv_words(tuple(ALL_THEORIES)), default=None,
                   help=f"comma-separated subset of {', '.join(ALL_THEORIES)} (default: all, or --quick's)")
    p.add_argument("--intervals", type=argtypes.sized("intervals"), default=None,
                   help="collocation intervals (default: 40 for linear, 80 for the stall theories; 16 with --quick)")
    p.add_argument("--degree", type=argtypes.sized("degree"), default=None,
                   help="collocation degree (default: 4; 3 with --quick)")
    p.add_argument("--no-mesh-check", action="store_true",
                   help="skip the half-mesh re-solve that gives accuracy_per_s")
    p.add_argument("--verbose", action="store_true", help="one progress line per solved point")
    options.add_jit_option(p)
    p.add_argument("--resume", action="store_true",
                   help="reuse branches already finished in --out by an interrupted run with the same settings")
    rotor_level.add_rotor_level_arguments(p)
    p.add_argument("--from-csv", default=None, metavar="FILE",
                   help="re-plot (and correlate) an earlier run's seed_figures.csv without solving (default: none, solve)")
    p.set_defaults(func=run)


def settings_from_args(args):
    """FigureSettings (quick or full) with the options given; ``jit`` travels inside the
    settings to the worker processes (no environment variable)."""
    from casrotor.seed import FigureSettings
    changes = {"verbose": bool(getattr(args, "verbose", False)), "jit": bool(getattr(args, "jit", False))}
    if args.rotor:
        changes["rotor"] = args.rotor
    if args.intervals:
        changes["intervals"] = args.intervals
    if args.degree:
        changes["degree"] = args.degree
    if args.no_mesh_check:
        changes["mesh_check"] = False
    if rotor_level.wants_rotor_level(args):
        changes |= {"inflow": args.inflow, "rotor_level": True, "n_blades": args.blades, "frame": args.frame}
    if args.analyses or args.theories:
        changes["branches"] = None
        base = FigureSettings.quick() if args.quick else FigureSettings.full()
        changes["analyses"] = args.analyses or base.analyses
        changes["theories"] = args.theories or base.theories
    return (FigureSettings.quick if args.quick else FigureSettings.full)(**changes)


def validate(args) -> None:
    """Refusals before any solve: options that do not apply, unreadable input files, an
    --out that cannot be written."""
    if args.from_csv is not None:
        applicable.refuse(args, SOLVE_ONLY + ("rotor_level", "inflow", "blades", "frame"),
                          "--from-csv re-plots an earlier run's CSV without solving (its rotor-level rows, "
                          "if any, are drawn)")
        paths.input_text_file(args.from_csv, "--from-csv")
    else:
        rotor_level.check_rotor_level_options(args)
    if args.data is not None:
        paths.input_text_file(args.data, "--data")
    if args.rotor is not None:      # read here, not first in the workers after the run has started
        options.load(args)
    paths.output_folder(args.out, "--out")


def run(args) -> int:
    from casrotor.errors import InputError
    from casrotor.sweep.executors import make_executor
    from casrotor.seed import replot, run_figures
    validate(args)
    settings = settings_from_args(args)
    if args.from_csv:
        replot(args.from_csv, args.out, settings, data=args.data)
        print(f"re-plotted {args.from_csv} into {args.out}")
        return 0
    if args.serial and (args.scheduler or args.workers):
        raise InputError("--serial cannot be combined with --scheduler or --workers")
    if args.scheduler and args.workers:
        raise InputError("--workers applies to local processes; with --scheduler the cluster's "
                         "workers are used")
    kind = "serial" if args.serial else "processes"
    with make_executor(kind, workers=args.workers, scheduler=args.scheduler) as ex:
        manifest = run_figures(args.out, settings, executor=ex, data=args.data, resume=args.resume)
    if manifest["unconverged_points"]:
        print(f"casrotor: warning: {manifest['unconverged_points']} point(s) did not converge "
              "(gaps in the figures, converged=False in the CSV)", file=sys.stderr)
        return 3
    return 0

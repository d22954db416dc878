"""Shared command-line vocabulary: argument types, the option groups several commands share, and
the functions that turn the parsed words into casrotor objects (rotor, operating point, blade,
method, trim). The command modules (casrotor.cli.stability, sweep, ...) import from here;
nothing here imports a command module.

Angles are in degrees on the command line and radians inside (OperatingPoint.from_degrees).
A bad word is an argparse error (one line, exit 2) or an InputError (exit 2, casrotor.cli.main).
"""

from __future__ import annotations

import os

from casrotor.aero.registry import AERO_THEORIES
from casrotor.blade.defaults import describe_spanwise_defaults
from casrotor.blade.solve_budgets import default_max_iter, describe_defaults as describe_max_iter
from casrotor.cli import argtypes as types
from casrotor.errors import InputError
from casrotor.rotor.params import HINGE_SEQUENCES
from casrotor.structure.registry import STRUCTURES


# The operating-point defaults of every command: the seed's test conditions (Barwey & Gaonkar
# 1994: shaft tilt 16 deg aft, collectives 0 and 3 deg, R = 0); a single point takes
# theta0 = 3 deg, a sweep both collectives of the seed's figures. Hover (mu = 0) for one point.
DEFAULTS = {"mu": 0.0, "mu_sweep": "0:0.55:0.05", "theta0_deg": 3.0, "theta0_sweep": "0,3",
            "alpha_s_deg": 16.0, "coupling": 0.0, "G": 0.0}


# ------------------------------------------------------------------------------ option groups
def add_point_options(sp, *, sweep: bool) -> None:
    """Rotor, blade model, operating point and method options of stability, sweep, trim,
    sensitivity and boundary. ``sweep``: --mu and --theta0 take lists. Ranges:
    casrotor.limits; defaults: DEFAULTS."""
    sp.add_argument("rotor", nargs="?", default=None, help="rotor TOML file or shipped name (default: experimental_rotor)")
    sp.add_argument("--structure", choices=STRUCTURES, default="rigid-flap-lag", help="structural model")
    sp.add_argument("--aero", choices=AERO_THEORIES, default="linear", help="aerodynamic theory")
    sp.add_argument("--G", type=types.ranged("G"), default=DEFAULTS["G"],
                    help="root-flexure bending-torsion coupling factor in [0, 1] [-] (flap-lag-torsion only)")
    if sweep:
        sp.add_argument("--mu", type=types.ranged_list("mu"), default=types.values_list(DEFAULTS["mu_sweep"]),
                        help=f"advance ratios [-], a list or start:stop:step (default: {DEFAULTS['mu_sweep']})")
        sp.add_argument("--theta0", type=types.ranged_list("theta0"), default=types.values_list(DEFAULTS["theta0_sweep"]),
                        help=f"collective(s) [deg], e.g. 0,3 (default: {DEFAULTS['theta0_sweep']})")
    else:
        sp.add_argument("--mu", type=types.ranged("mu"), default=DEFAULTS["mu"], help="advance ratio [-]")
        sp.add_argument("--theta0", type=types.ranged("theta0"), default=DEFAULTS["theta0_deg"],
                        help="collective pitch [deg]")
    sp.add_argument("--alpha-s", type=types.ranged("alpha_s"), default=DEFAULTS["alpha_s_deg"],
                    help="shaft tilt, positive aft [deg]")
    sp.add_argument("--coupling", type=types.ranged("coupling"), default=DEFAULTS["coupling"],
                    help="flap-lag structural coupling ratio R in [0, 1] [-]")
    sp.add_argument("--method", choices=("collocation", "shooting"), default="collocation", help="periodic method")
    sp.add_argument("--intervals", type=types.sized("intervals"), default=None,
                    help="collocation intervals (default: 40 for linear, 80 for the stall theories)")
    sp.add_argument("--degree", type=types.sized("degree"), default=4, help="collocation degree")
    sp.add_argument("--scheme", choices=("legendre", "radau"), default="legendre", help="collocation points")
    sp.add_argument("--segments", type=types.sized("segments"), default=2,
                    help="shooting segments (docs/method_study.md)")
    sp.add_argument("--max-iter", type=types.sized("max_iter"), default=None,
                    help=f"IPOPT or Newton iteration limit (default: {describe_max_iter()})")
    sp.add_argument("--spanwise", choices=("default", "seed"), default="default",
                    help=f"spanwise quadrature: the theory's default (elements x Gauss points: "
                         f"{describe_spanwise_defaults()}) or the seed's 5 midpoint stations")
    sp.add_argument("--elements", type=types.sized("elements"), default=None,
                    help="spanwise aerodynamic elements (default: from --spanwise)")
    sp.add_argument("--gauss-points", type=types.sized("gauss_points"), default=None,
                    help="Gauss points per spanwise element (default: from --spanwise)")
    sp.add_argument("--hinge-sequence", choices=HINGE_SEQUENCES, default=None,
                    help="rigid blade's rotation order (default: the rotor file's, lag-flap in the shipped rotor)")
    add_jit_option(sp)


def jit_from_environment() -> bool:
    """CASROTOR_JIT (1/yes/true) as the default of --jit. Only the command line reads it; the
    library takes ``jit`` as an explicit argument (Collocation, FigureSettings)."""
    return os.environ.get("CASROTOR_JIT", "").strip().lower() in ("1", "yes", "true")


def add_jit_option(parser) -> None:
    """``--jit``: collocation evaluates the blade equations by compiled C (casrotor.periodic.
    compiled); needs a C compiler; the first use of a model compiles (seconds to a minute
    or two for the largest), later runs reuse the cached library. Default: CASROTOR_JIT."""
    parser.add_argument("--jit", action="store_true", default=jit_from_environment(),
                        help="compile the blade equations with the C compiler (cached; faster solves, "
                             "first use per model pays the compile)")


def add_trim_options(sp, *, required: bool) -> None:
    """--trim, --ct, --ct-sigma. ``required``: the trim command (a trim kind other than
    untrimmed, default thrust); otherwise default untrimmed."""
    from casrotor.design.trim import KINDS
    sp.add_argument("--trim", choices=KINDS if not required else KINDS[1:], default="thrust" if required else "untrimmed",
                    help="trim: controls as unknowns of the periodic problem")
    sp.add_argument("--ct", type=types.ranged("ct"), default=None, help="target thrust coefficient C_T [-] (default: none)")
    sp.add_argument("--ct-sigma", type=types.ranged("ct_sigma"), default=None,
                    help="target C_T / sigma [-], instead of --ct (default: none)")


# ------------------------------------------------------------------------------ words -> objects
def load(args):
    """The rotor named by the positional ROTOR (file or shipped name), else the default rotor."""
    from casrotor.rotor import load_rotor
    if args.rotor is not None and not args.rotor.strip():
        raise InputError("ROTOR: empty name; give a rotor TOML file or a shipped name, or leave it out")
    from casrotor.cli.paths import os_errors_refused
    from casrotor.cli.rotor_tables import check_structure_tables
    with os_errors_refused("ROTOR"):
        rotor = load_rotor(args.rotor) if args.rotor is not None else load_rotor()
    check_structure_tables(rotor, getattr(args, "structure", None))   # before any solve
    return rotor


def operating_point(args, mu, theta0):
    """OperatingPoint at advance ratio ``mu`` and collective ``theta0`` [deg] with --alpha-s
    [deg], --coupling and --G."""
    from casrotor.rotor.operating import OperatingPoint
    return OperatingPoint.from_degrees(mu=mu, alpha_s_deg=args.alpha_s, theta0_deg=theta0,
                                       coupling=args.coupling, G=args.G)


def blade_spec(args):
    """The BladeSpec named by --structure, --aero, the spanwise options and --hinge-sequence."""
    from casrotor.blade.spec import BladeSpec
    return BladeSpec(args.structure, args.aero, spanwise_mesh(args),
                     hinge_sequence=getattr(args, "hinge_sequence", None))


def spanwise_mesh(args):
    """The SpanwiseMesh of --spanwise (the theory's default or the seed's five midpoints),
    with --elements and --gauss-points overriding its parts."""
    from casrotor.blade.defaults import SEED_SPANWISE, default_spanwise
    from casrotor.blade.model import SpanwiseMesh
    base = SEED_SPANWISE if args.spanwise == "seed" else default_spanwise(args.aero)
    return SpanwiseMesh(elements=args.elements or base.elements, points=args.gauss_points or base.points)


def intervals(args) -> int:
    """--intervals, or the default for the aero theory (casrotor.blade.defaults)."""
    from casrotor.blade.defaults import default_intervals
    return args.intervals if args.intervals is not None else default_intervals(args.aero)


def max_iter(args, method_name: str) -> int:
    """--max-iter, or the default of ``method_name`` for the theory (casrotor.blade.solve_budgets)."""
    return args.max_iter if args.max_iter is not None else default_max_iter(args.aero, method_name)


def method(args):
    """The periodic method named by --method with its mesh, iteration limit and --jit."""
    from casrotor.periodic.collocation import Collocation
    from casrotor.periodic.shooting import Shooting
    if args.method == "collocation":
        return Collocation(intervals=intervals(args), degree=args.degree, scheme=args.scheme,
                           max_iter=max_iter(args, "collocation"), jit=args.jit)
    return Shooting(segments=args.segments, max_iter=max_iter(args, "shooting"))


def other_method(args):
    """The method ``stability --check`` compares with: shooting on --segments for collocation,
    collocation on --intervals x --degree for shooting (library defaults otherwise).
    Kept as-is until Collocation/Shooting.counterpart() replaces it (that one carries
    --max-iter and not --segments, so the switch changes what --check solves)."""
    from casrotor.periodic.collocation import Collocation
    from casrotor.periodic.shooting import Shooting
    if args.method == "collocation":
        return Shooting(segments=args.segments)
    return Collocation(intervals=intervals(args), degree=args.degree, jit=args.jit,
                       max_iter=default_max_iter(args.aero, "collocation"))


def check_trim_parameters(args, names, option: str) -> None:
    """InputError when one of ``names`` (parameters to differentiate or trace) is an unknown of
    the trim (--trim thrust frees theta0; moment all three controls), or is ct without a
    trim. Checked before the solve (the library's own check runs after the model is built)."""
    free = trim(args).free
    for name in names:
        if name in free:
            raise InputError(f"{option}: {name} is an unknown of the {args.trim} trim, not a parameter; "
                             f"use ct (the thrust target) instead")
        if name == "ct" and args.trim == "untrimmed":
            raise InputError(f"{option}: ct is the thrust target of a trimmed point; give --trim thrust or moment")


def trim(args):
    """The Trim named by --trim, --ct and --ct-sigma (exactly one target for a trimmed point)."""
    from casrotor.design.trim import Trim
    if args.trim == "untrimmed":
        if args.ct is not None or args.ct_sigma is not None:
            raise InputError("--ct and --ct-sigma need --trim thrust or --trim moment")
        return Trim()
    if (args.ct is None) == (args.ct_sigma is None):
        raise InputError(f"--trim {args.trim} needs exactly one of --ct and --ct-sigma")
    return Trim(args.trim, args.ct, args.ct_sigma)

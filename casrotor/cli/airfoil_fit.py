"""``casrotor airfoil-fit``: identify dynamic-stall coefficients from McAlister loops (one IPOPT NLP).

    casrotor airfoil-fit --frames 14219,8222,10108 --out models/onera/naca0012_identified.toml
    casrotor airfoil-fit --theory beddoes-leishman --frames 14219,8222,10108 \
        --out models/beddoes_leishman/naca0012_identified.toml

The frames' loops are periodic orbits of the section model under their pitch oscillation;
collocation of every frame, periodicity and the coefficients are solved together by IPOPT
(casrotor.aero.identification, docs/theory/dynamic_stall_fit.md). The coefficient file is
written with its provenance (frames fitted, weights, prior, residuals per frame).
"""

from __future__ import annotations

import math
from pathlib import Path

from casrotor.cli import argtypes, paths
from casrotor.errors import InputError


def register(subparsers):
    """Add the ``airfoil-fit`` subcommand to an argparse subparsers object."""
    p = subparsers.add_parser("airfoil-fit", help="identify dynamic-stall coefficients (ONERA or "
                              "Beddoes-Leishman) from measured loops")
    p.add_argument("--frames", required=True, help="comma-separated McAlister frame numbers to fit")
    p.add_argument("--theory", default="onera", choices=("onera", "beddoes-leishman"),
                   help="theory whose coefficients are identified (default: onera)")
    p.add_argument("--airfoil", default="naca0012", help="static table the model uses (models/airfoils)")
    p.add_argument("--base", default="naca0012", help="literature coefficient set: start, prior and "
                   "fixed values (name in models/onera or models/beddoes_leishman, or a path)")
    p.add_argument("--free", default="default", help="'default' (ONERA: all stalled-part laws to dCz^4; "
                   "Beddoes-Leishman: T_p,T_f,K_1), 'linear-laws' (ONERA, to dCz^2) or a comma-separated "
                   "list of parameter names")
    p.add_argument("--weights", default="cl=1,cd=1,cm=4", help="weights per coefficient, e.g. cl=1,cd=1,cm=4")
    p.add_argument("--prior-weight", type=argtypes.finite, default=None, help="pull toward the base set (default: 1e-4)")
    p.add_argument("--max-step", type=argtypes.finite, default=1.0, help="largest collocation interval [semichords]")
    p.add_argument("--out", help="coefficient file to write (TOML) (default: print only)")
    p.add_argument("--verbose", action="store_true", help="IPOPT iteration log")
    p.set_defaults(func=run)
    return p


def parse_frames(text):
    try:
        frames = [int(f) for f in str(text).split(",") if f.strip()]
    except ValueError:
        raise InputError(f"airfoil-fit: --frames must be comma-separated integers, got {text!r}") from None
    if not frames:
        raise InputError("airfoil-fit: --frames is empty")
    return frames


def parse_weights(text):
    out = {}
    for item in str(text).split(","):
        key, _, val = item.partition("=")
        key = key.strip()
        try:
            v = float(val)
        except ValueError:
            v = math.nan
        if key not in ("cl", "cd", "cm") or not math.isfinite(v) or v < 0:
            raise InputError(f"airfoil-fit: --weights item {item!r}: need cl|cd|cm=number >= 0")
        out[key] = v
    return out


def run(args) -> int:
    from casrotor.aero import identification as idf
    from casrotor.aero.oscillation import mcalister_frames

    frames = parse_frames(args.frames)
    if args.out is not None:        # before the fit: a result must not be computed and then lost to its path
        paths.output_file(args.out, "--out", suffixes=(".toml",))
    fam = idf.FAMILIES[args.theory]
    if args.free == "default":
        free = fam.default_free
    elif args.free == "linear-laws" and args.theory == "onera":
        free = idf.LINEAR_LAWS_FREE
    else:
        free = tuple(s.strip() for s in args.free.split(",") if s.strip())
        if not free:
            raise InputError("airfoil-fit: --free names no parameter; give 'default', 'linear-laws' or a list")
    prior = idf.DEFAULT_PRIOR if args.prior_weight is None else args.prior_weight
    if not (math.isfinite(prior) and prior >= 0) or not (math.isfinite(args.max_step) and args.max_step > 0):
        raise InputError("airfoil-fit: need --prior-weight >= 0 and --max-step > 0")
    with paths.os_errors_refused("airfoil-fit: --airfoil or --base"):
        data = [idf.FrameData.from_mcalister(f) for f in frames]
        problem = idf.FitProblem(data, base=args.base, free=free, airfoil=args.airfoil, theory=args.theory,
                                 weights=parse_weights(args.weights), prior_weight=prior, max_step=args.max_step)
    result = idf.identify(problem, verbose=args.verbose)
    print(result.summary())
    if args.out:
        held = sorted(set(mcalister_frames()) - set(frames))
        label = "ONERA" if args.theory == "onera" else "Beddoes-Leishman-type (HGM)"
        text = fam.toml(
            result,
            header=(f"{label} coefficients for {args.airfoil.upper()} IDENTIFIED by casrotor airfoil-fit\n"
                    "(periodic least squares, casrotor/aero/identification.py, docs/theory/dynamic_stall_fit.md).\n"
                    f"Command: casrotor airfoil-fit --theory {args.theory} --frames {args.frames}"
                    f" --airfoil {args.airfoil} --base {args.base} --free {args.free} --weights {args.weights}"
                    + (f" --prior-weight {args.prior_weight:g}" if args.prior_weight is not None else "")
                    + (f" --max-step {args.max_step:g}" if args.max_step != 1.0 else "")
                    + f" --out {args.out}\n"
                    "Every law below is an output of that fit (no value typed by hand); parameters not\n"
                    "listed in free_parameters are the base set's values, copied unchanged."),
            source=(f"Identified from McAlister, Pucci, McCroskey & Carr (1982), NASA TM-84245, NACA 0012 "
                    f"frames {', '.join(map(str, frames))} (models/airfoils/mcalister1982_naca0012_*.csv), "
                    f"static table models/airfoils/{args.airfoil}.csv with Prandtl-Glauert at each frame's "
                    f"Mach number; fixed parameters, start and prior from "
                    f"models/{fam.models_folder}/{args.base}.toml."),
            extra_provenance={"frames_held_back": "[" + ", ".join(f'"{f}"' for f in held) + "]",
                              "airfoil_table": f'"{args.airfoil}"', "base_set": f'"{args.base}"'})
        out = Path(args.out)
        out.write_text(text, encoding="utf-8")
        fam.read_back(out)   # the file must read back
        print(f"  wrote {out}")
    return 0


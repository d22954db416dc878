"""The Beddoes-Leishman-type theory against data: the static estimate of its moment constant K_1
and its loops on the McAlister et al. (1982) NACA 0012 frames (docs/theory/beddoes_leishman.md).

    python -m casrotor.aero.bl_mcalister        # the five-frame table of that document
"""

from __future__ import annotations

import math

import numpy as np

from casrotor.aero.beddoes_leishman import BeddoesLeishmanCoefficients, BeddoesLeishmanStall
from casrotor.aero.quasisteady import StallDeficits
from casrotor.aero.section import LinearCoefficients

__all__ = ["MCALISTER_FRAMES", "estimate_moment_k1", "mcalister_table", "print_table"]


def estimate_moment_k1(airfoil="naca0012", range_deg=(0.0, 25.0), linear: LinearCoefficients = None):
    """Least-squares K_1 of C_m,s - C_m0 ~ K_1 C_l,s (1 - f) on the static table over range_deg:
    LB's centre-of-pressure law, fitted to the *static* curves only (no dynamic data)."""
    from casrotor.aero.oscillation import table_linear_coefficients
    from casrotor.aero.quasisteady import smooth_airfoil
    af = smooth_airfoil(airfoil) if isinstance(airfoil, str) else airfoil
    lin = linear or table_linear_coefficients(af)
    th = BeddoesLeishmanStall(BeddoesLeishmanCoefficients(0.165, 0.335, 0.0455, 0.3, 1.7, 3.0, 0.0),
                              StallDeficits.build(af, lin))
    al = np.radians(np.linspace(*range_deg, 101))
    f, _ = th.separation(al)
    x = af.cl.numeric(al) * (1.0 - f)
    y = af.cm.numeric(al) - lin.cm0
    return float(np.dot(x, y) / np.dot(x, x))


MCALISTER_FRAMES = (10221, 10208, 9213, 14219, 9208)


def mcalister_table(frames=MCALISTER_FRAMES, theories=("quasisteady", "dynamic-stall", "beddoes-leishman"),
                    newton_tol=1e-8):
    """Rows (frame, theory, coefficient, rms, max |err|, model peak, measured peak) of each
    theory's periodic loop against the McAlister et al. (1982) points, errors on each point's
    own stroke (casrotor.aero.oscillation.loop_errors). Peak: max for cl and cd, min for cm.
    Setup as tests/validation/test_mcalister_loops.py (NACA 0012 table, Prandtl-Glauert at the
    frame's Mach, refined-linear constants from the table). A theory whose Newton iteration
    fails gets a row with NaN and the error text."""
    from casrotor.aero.onera import OneraDynamicStall
    from casrotor.aero.oscillation import (Oscillation, loop_errors, mcalister_frame, mcalister_points,
                                           periodic_loop, table_linear_coefficients)
    from casrotor.aero.quasisteady import QuasisteadyStall, smooth_airfoil
    from casrotor.errors import ConvergenceError
    classes = {"quasisteady": QuasisteadyStall, "dynamic-stall": OneraDynamicStall,
               "beddoes-leishman": BeddoesLeishmanStall}
    rows = []
    for frame in frames:
        fr = mcalister_frame(frame)
        af = smooth_airfoil("naca0012").with_mach(fr["mach"])
        lin = table_linear_coefficients(af)
        osc = Oscillation(fr["mean_deg"], fr["amplitude_deg"], fr["k"])
        for name in theories:
            th = classes[name].create(lin, af)
            try:
                loop = periodic_loop(th, osc, tol=newton_tol)
            except ConvergenceError as exc:
                rows.extend((frame, name, c, math.nan, math.nan, math.nan, math.nan, str(exc))
                            for c in ("cl", "cd", "cm"))
                continue
            for c in ("cl", "cd", "cm"):
                a, v = mcalister_points(frame, c)
                e = loop_errors(loop, a, v, coefficient=c)
                model = getattr(loop, c)
                peak = (model.min(), v.min()) if c == "cm" else (model.max(), v.max())
                rows.append((frame, name, c, float(np.sqrt(np.mean(e ** 2))), float(np.max(np.abs(e))),
                             float(peak[0]), float(peak[1]), ""))
    return rows


def print_table(rows):
    print("| frame | theory | coef | rms | max err | model peak | measured peak |")
    print("|---|---|---|---|---|---|---|")
    for fr, th, c, rms, emax, pm, pd, note in rows:
        print(f"| {fr} | {th} | {c} | {rms:.3f} | {emax:.3f} | {pm:.3f} | {pd:.3f} |" + (f" {note}" if note else ""))


if __name__ == "__main__":  # python -m casrotor.aero.bl_mcalister
    print_table(mcalister_table())

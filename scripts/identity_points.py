"""Lag damping at the issue-16 identity points, for several collocation variants in one process.

    python scripts/identity_points.py [VARIANTS [POINTS]]
        VARIANTS: ';'-separated, each a comma list of Collocation options (jit, condensed,
                  intervals=N) or 'default' (default: 'default;condensed')
        POINTS:   comma list of rigid-lin, rigid-ds, flt-lin, mflt-lin, mflt-ds (default: all)

The points (mu = 0.3, theta0 = 3 deg, alpha_s = 16 deg, default spanwise quadrature of the
theory, default collocation mesh): rigid flap-lag linear and dynamic stall, flap-lag-torsion
with G = 1 linear, modified flap-lag-torsion linear and dynamic stall. For each variant: the lag
damping (repr, all digits), its difference from the first variant, and the CPU seconds of the
cold point. A change of the solver must leave these within 1e-9 1/s of the reference
(issue 16: "same lag damping as today's full transcription to 1e-9").
"""

import sys
import time

from casrotor.blade.defaults import default_collocation
from casrotor.blade.spec import BladeSpec
from casrotor.blade.stability import stability_point
from casrotor.rotor import load_rotor
from casrotor.rotor.operating import OperatingPoint

POINTS = {
    "rigid-lin": ("rigid-flap-lag", "linear", 0.0),
    "rigid-ds": ("rigid-flap-lag", "dynamic-stall", 0.0),
    "flt-lin": ("flap-lag-torsion", "linear", 1.0),
    "mflt-lin": ("modified-flap-lag-torsion", "linear", 0.0),
    "mflt-ds": ("modified-flap-lag-torsion", "dynamic-stall", 0.0),
}


def variant(text: str) -> dict:
    if text.strip() in ("", "default"):
        return {}
    out = {}
    for item in text.split(","):
        key, _, value = item.strip().partition("=")
        out[key] = int(value) if value else True
    return out


def main(variants="default;condensed", points=",".join(POINTS)):
    rotor = load_rotor()
    opts = [variant(v) for v in variants.split(";")]
    for name in points.split(","):
        structure, aero, G = POINTS[name]
        op = OperatingPoint.from_degrees(mu=0.3, alpha_s_deg=16.0, theta0_deg=3.0, G=G)
        blade = BladeSpec(structure, aero)
        ref = None
        for o in opts:
            t = time.process_time()
            res = stability_point(rotor, op, blade, method=default_collocation(aero, **o))
            cpu = time.process_time() - t
            lam = res.lag_mode.damping_per_s
            ref = lam if ref is None else ref
            print(f"{name:9s} {str(o):40s} {lam!r:>24} 1/s  diff {abs(lam - ref):.1e}  cold {cpu:.2f} s CPU "
                  f"({res.orbit.stats.get('iterations')} it)", flush=True)


if __name__ == "__main__":
    main(*sys.argv[1:])

"""Which inflow state carries the change in rotor lag damping with dynamic inflow (a diagnostic
of issue 18's seed study, not a model option): the rigid flap-lag blade, linear theory, the
seed's alpha_s = 16 deg, theta0 = 3 deg, R = 0, 3-blade rotor, with the Pitt-Peters rates
(casrotor.rotorsystem.pitt_peters.inflow_rate) replaced, for this process only, by

    full          the model as shipped
    uniform-only  lambda_c, lambda_s held at zero (rates -10 lambda_c, -10 lambda_s)
    no-cos        lambda_c held at zero
    no-sin        lambda_s held at zero
    fast          every rate times 100 (apparent masses / 100: the quasi-static inflow limit)

Held states decay at 10 per radian from a zero start, i.e. stay zero; "uniform-only" is not
momentum inflow (the skew coupling of Lt still enters its first row).

    .venv/bin/python scripts/dynamic_inflow_ablation.py full no-sin ...
"""

from __future__ import annotations

import sys

import casadi as ca
import numpy as np

import casrotor.rotorsystem.model as rotor_model_module
from casrotor.blade.spec import BladeSpec
from casrotor.blade.stability import stability_point
from casrotor.rotor import load_rotor
from casrotor.rotor.operating import OperatingPoint
from casrotor.rotorsystem.pitt_peters import inflow_rate

VARIANTS = ("full", "uniform-only", "no-cos", "no-sin", "fast")


def variant_rate(variant):
    """The replacement of inflow_rate for ``variant`` (module docstring)."""
    def rate(lam, loads, mu, alpha_s, apparent="pitt-peters"):
        r = inflow_rate(lam, loads, mu, alpha_s, apparent)
        held = {"uniform-only": (1, 2), "no-cos": (1,), "no-sin": (2,)}.get(variant, ())
        if variant == "fast":
            return 100 * r
        return ca.vertcat(*[-10 * lam[k] if k in held else r[k] for k in range(3)])
    return rate


def main(argv=None):
    variants = (argv if argv is not None else sys.argv[1:]) or VARIANTS
    spec = BladeSpec("rigid-flap-lag", "linear")
    for variant in variants:
        if variant not in VARIANTS:
            raise SystemExit(f"unknown variant {variant!r}; choose from {', '.join(VARIANTS)}")
        rotor_model_module.inflow_rate = variant_rate(variant)
        rotor = load_rotor()   # a new owner: the model caches build this variant's rotor model
        from casrotor.rotorsystem.stability import rotor_stability_point
        for mu in (0.1, 0.3):
            op = OperatingPoint.from_degrees(mu=mu, alpha_s_deg=16.0, theta0_deg=3.0, coupling=0.0)
            blade = stability_point(rotor, op, spec)
            res = rotor_stability_point(rotor, op, spec, inflow="dynamic", blade_orbit=blade.orbit)
            lag = "  ".join(f"{m.name[6:]} {m.damping_per_s:+.4f}" for m in res.modes if m.name.startswith("lag-1"))
            lam = [float(np.mean(v)) for v in res.inflow_orbit["states"].values()]
            print(f"{variant:13s} mu {mu:.1f}: blade {blade.lag_mode.damping_per_s:+.4f}  rotor {lag}  "
                  f"C_T {res.mean_loads[0]:.5f}  mean lambda_0, c, s {lam[0]:+.5f} {lam[1]:+.5f} {lam[2]:+.5f}",
                  flush=True)


if __name__ == "__main__":
    main()

"""Print the verification residuals of the rotor-level analysis (issue 18) on the rigid
flap-lag blade with linear aerodynamics (the tests in tests/rotorsystem assert bounds; this
prints the measured values for the record).

    .venv/bin/python scripts/rotor_level_verification.py [--shooting] [--frozen-only --structure S]

``--structure S --frozen-only``: only the frozen-inflow check (hover and mu = 0.3) of another
blade structure (e.g. flap-lag-torsion, the elastic case of the slow test).
"""

from __future__ import annotations

import argparse

import casadi as ca
import numpy as np

from casrotor.blade.point import blade_model, periodic_problem
from casrotor.blade.spec import BladeSpec
from casrotor.floquet.analysis import product
from casrotor.periodic.collocation import Collocation
from casrotor.periodic.shooting import Shooting
from casrotor.rotor import load_rotor
from casrotor.rotor.operating import OperatingPoint
from casrotor.rotorsystem.passage import passage_exponents
from casrotor.rotorsystem.problem import rotor_problem
from casrotor.rotorsystem.stability import rotor_stability_point

ROTOR, SPEC, METHOD = load_rotor(), BladeSpec(), Collocation(intervals=42)
HOVER = OperatingPoint.from_degrees(mu=0.0, theta0_deg=5.0, coupling=1.0)
FORWARD = OperatingPoint.from_degrees(mu=0.3, alpha_s_deg=4.0, theta0_deg=5.0, coupling=1.0)


def nearest(a, b):
    """max over a of the distance to the nearest element of b."""
    return max(np.abs(np.asarray(b) - x).min() for x in a)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--shooting", action="store_true", help="also collocation against shooting (slow)")
    ap.add_argument("--structure", default="rigid-flap-lag", help="blade structure of the frozen-inflow check")
    ap.add_argument("--frozen-only", action="store_true", help="only the frozen-inflow check")
    args = ap.parse_args(argv)
    spec = BladeSpec(structure=args.structure)
    model = blade_model(ROTOR, spec)
    for name, op in (("hover", HOVER), ("mu 0.3", FORWARD)):
        problem = periodic_problem(model, op)
        orbit = METHOD.solve(problem)
        blade_mult = np.linalg.eigvals(product(METHOD.transition_factors(problem, orbit)[1]))
        res = rotor_stability_point(ROTOR, op, spec, inflow="uniform", frame="blade", method=METHOD, blade_orbit=orbit)
        rm = np.linalg.eigvals(res.floquet.monodromy)
        # each blade multiplier once per blade: the third nearest rotor multiplier
        third = max(np.sort(np.abs(rm - b))[2] / max(1.0, abs(b)) for b in blade_mult)
        print(f"frozen inflow, {spec.structure}, {name}: max |rotor - blade multiplier| = "
              f"{nearest(blade_mult, rm):.2e}; third-nearest (relative to max(1, |mu|)) {third:.2e}")
    if args.frozen_only:
        return
    res = rotor_stability_point(ROTOR, HOVER, SPEC, inflow="dynamic", frame="multiblade", method=METHOD)
    m, o = res.model, res.orbit
    X = ca.SX.sym("X", m.n_x)
    eigs = np.linalg.eigvals(np.asarray(ca.Function("J", [X], [ca.jacobian(m.rhs(X, 0.0, o.z, o.p), X)])(o.x_nodes[0])))
    etas = [-md.damping_per_s / ROTOR.rotor_speed_rad_s + 1j * md.fixed_frequency_per_rev for md in res.modes]
    print(f"hover, dynamic inflow: max |Floquet exponent - multiblade eigenvalue| = {nearest(etas, eigs):.2e} "
          f"(orbit spread {np.ptp(o.x_dense, axis=0).max():.1e})")
    passage = rotor_stability_point(ROTOR, FORWARD, SPEC, inflow="dynamic", frame="multiblade", method=METHOD)
    full = rotor_stability_point(ROTOR, FORWARD, SPEC, inflow="dynamic", frame="blade", method=METHOD)
    mp = np.linalg.eigvals(passage.floquet.monodromy) ** 3
    mf = np.linalg.eigvals(full.floquet.monodromy)
    times, factors = full.orbit.method.transition_factors(rotor_problem(full.model, FORWARD), full.orbit)
    mg = np.exp(passage_exponents(full.model, times, factors) * 2 * np.pi)
    print(f"mu 0.3, dynamic inflow: max |passage^3 - revolution multiplier| = {nearest(mf, mp):.2e}; "
          f"permutation operator of the revolution's factors: {nearest(mf, mg):.2e}")
    tw = rotor_stability_point(ROTOR, FORWARD, SPEC, inflow="dynamic", frame="twisted", method=METHOD)
    mt = np.linalg.eigvals(tw.floquet.monodromy)
    print(f"mu 0.3, dynamic inflow: max |twisted - multiblade passage multiplier| = "
          f"{nearest(np.linalg.eigvals(passage.floquet.monodromy), mt):.2e}")
    for md in passage.modes:
        print(f"  {md.name:22s} {md.damping_per_s:11.6f} 1/s  fixed {md.fixed_frequency_per_rev:.4f}  "
              f"rotating {md.rotating_frequency_per_rev:.4f} /rev")
    if args.shooting:
        sho = rotor_stability_point(ROTOR, FORWARD, SPEC, inflow="dynamic", method=Shooting())
        for name in ("lag-1 regressing", "lag-1 collective", "lag-1 progressing"):
            d = abs(passage.mode(name).damping_per_s - sho.mode(name).damping_per_s)
            print(f"collocation - shooting, {name}: {d:.2e} 1/s")


if __name__ == "__main__":
    main()

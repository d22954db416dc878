"""Cost of one rotor-level stability point against the single blade (issue 18 targets).

Prints, for each blade model: its state count, the rotor's, the wall and CPU time of a warm
single-blade point (orbit from the zero state + Floquet, the model and solver already built), of
a warm rotor point by the chosen one-passage route (default: twisted, the default route of
casrotor.rotorsystem.stability for odd N; start: the blade's solved orbit), their ratios, the
one-off build times, and the peak resident memory of the process. Phase by phase:
scripts/rotor_level_profile.py.

    .venv/bin/python scripts/rotor_level_cost.py [--structure S] [--aero A] [--mu MU] [--inflow I]
"""

from __future__ import annotations

import argparse
import resource
import time

import numpy as np

from casrotor.blade.defaults import default_collocation
from casrotor.blade.point import analyse_orbit, blade_model, periodic_problem
from casrotor.blade.spec import BladeSpec
from casrotor.rotor import load_rotor
from casrotor.rotor.operating import OperatingPoint
from casrotor.rotorsystem.stability import rotor_stability_point


def _blade_point(model, op, method, guess=None):
    start, cpu = time.perf_counter(), time.process_time()
    problem = periodic_problem(model, op)
    orbit = method.solve(problem, guess)
    floquet = analyse_orbit(model, problem, orbit)
    return orbit, floquet, (time.perf_counter() - start, time.process_time() - cpu)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--structure", default="rigid-flap-lag")
    ap.add_argument("--aero", default="linear")
    ap.add_argument("--mu", type=float, default=0.3)
    ap.add_argument("--theta0", type=float, default=5.0)
    ap.add_argument("--alpha", type=float, default=4.0)
    ap.add_argument("--inflow", default="dynamic")
    ap.add_argument("--blades", type=int, default=3)
    ap.add_argument("--repeat", type=int, default=2)
    ap.add_argument("--frame", default="twisted", choices=("multiblade", "twisted", "blade"),
                    help="rotor route: one passage in the multiblade frame, one passage in blade coordinates "
                         "(twisted boundary condition), or the whole revolution in blade coordinates")
    args = ap.parse_args(argv)
    rotor = load_rotor()
    spec = BladeSpec(structure=args.structure, aero=args.aero)
    op = OperatingPoint.from_degrees(mu=args.mu, alpha_s_deg=args.alpha, theta0_deg=args.theta0, coupling=1.0)
    method = default_collocation(spec.aero)
    t = time.perf_counter()
    model = blade_model(rotor, spec)
    orbit, _, first = _blade_point(model, op, method)
    build_blade = time.perf_counter() - t
    blade_times = [_blade_point(model, op, method)[2] for _ in range(args.repeat)]
    t = time.perf_counter()
    res = rotor_stability_point(rotor, op, spec, n_blades=args.blades, inflow=args.inflow, method=method,
                                blade_orbit=orbit, frame=args.frame)
    build_rotor = time.perf_counter() - t
    rotor_times = []
    for _ in range(args.repeat):
        t, c = time.perf_counter(), time.process_time()
        res = rotor_stability_point(rotor, op, spec, n_blades=args.blades, inflow=args.inflow, method=method,
                                    blade_orbit=orbit, frame=args.frame)
        rotor_times.append((time.perf_counter() - t, time.process_time() - c))
    tb, tr = min(t[0] for t in blade_times), min(t[0] for t in rotor_times)
    cb, cr = min(t[1] for t in blade_times), min(t[1] for t in rotor_times)
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0
    print(f"blade {spec.structure} / {spec.aero}: {model.n_x} states; rotor {args.blades} blades, "
          f"{args.inflow} inflow, route {args.frame}: {res.model.n_x} states, period {res.orbit.period:.4f} rad, "
          f"collocation N = {res.orbit.method.intervals} per rotor period (blade: {method.intervals} per rev)")
    print(f"warm point wall [s]: blade {tb:.3f}, rotor {tr:.3f}; ratio rotor/blade {tr / tb:.2f}")
    print(f"warm point CPU [s]: blade {cb:.3f}, rotor {cr:.3f}; ratio rotor/blade {cr / cb:.2f}; with the "
          f"blade orbit the rotor starts from: {(cr + cb) / cb:.2f}")
    print(f"first (build + solve) [s]: blade {build_blade:.1f}, rotor {build_rotor:.1f}; "
          f"rotor IPOPT iterations {res.orbit.stats.get('iterations')}; peak RSS {rss:.0f} MB")
    for m in res.modes:
        if not m.name.startswith(("aero",)):
            print(f"  {m.name:24s} damping {m.damping_per_s:10.5f} 1/s  fixed {m.fixed_frequency_per_rev:8.4f}/rev"
                  f"  rotating {m.rotating_frequency_per_rev:8.4f}/rev")


if __name__ == "__main__":
    main()

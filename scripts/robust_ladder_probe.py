"""How long the robust ladder (casrotor.sweep.robust.robust_point) takes to answer at one point,
and how: each rung's outcome with the wall time since the start, then the answer or the
one-line failure. Defaults: the case of issue 17 that ran for over 15 minutes before the
budgets (flap-lag-torsion, G = 0, linear, mu = 0.55, theta0 = 3 deg, alpha_s = 16 deg).

    python scripts/robust_ladder_probe.py
    python scripts/robust_ladder_probe.py --structure rigid-flap-lag --aero dynamic-stall --mu 0.4 --theta0 10
"""

from __future__ import annotations

import argparse
import os
import time

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")


class TimedLog(list):
    """A log list that stamps each line with the seconds since ``start``."""

    def __init__(self, start):
        super().__init__()
        self.start = start

    def append(self, line):
        stamped = f"[{time.perf_counter() - self.start:7.1f} s, load {os.getloadavg()[0]:.1f}] {line}"
        print(stamped, flush=True)
        super().append(stamped)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--structure", default="flap-lag-torsion")
    p.add_argument("--aero", default="linear")
    p.add_argument("--G", type=float, default=0.0)
    p.add_argument("--mu", type=float, default=0.55)
    p.add_argument("--theta0", type=float, default=3.0, help="[deg]")
    p.add_argument("--alpha-s", type=float, default=16.0, help="[deg]")
    p.add_argument("--budget", type=float, default=None, help="ladder wall budget [s] (default: the library's)")
    args = p.parse_args()

    from casrotor.blade.defaults import default_spanwise
    from casrotor.blade.spec import BladeSpec
    from casrotor.errors import ConvergenceError
    from casrotor.rotor import load_rotor
    from casrotor.rotor.operating import OperatingPoint
    from casrotor.sweep import robust

    rotor = load_rotor()
    blade = BladeSpec(args.structure, args.aero, default_spanwise(args.aero))
    op = OperatingPoint.from_degrees(mu=args.mu, theta0_deg=args.theta0, alpha_s_deg=args.alpha_s,
                                     G=args.G if args.structure == "flap-lag-torsion" else 0.0)
    budget = robust.DEFAULT_BUDGET_S if args.budget is None else args.budget
    start = time.perf_counter()
    c = time.process_time()
    log = TimedLog(start)
    print(f"{args.structure}, {args.aero}, mu {args.mu}, theta0 {args.theta0} deg, alpha_s {args.alpha_s} deg, "
          f"budget {budget:g} s, load {os.getloadavg()[0]:.1f}", flush=True)
    try:
        res = robust.robust_point(rotor, op, blade, log=log, budget_s=budget)
        verdict = f"answer: lag {res.lag_mode.damping_per_s:+.5f} 1/s by {res.accuracy['strategy']}"
    except ConvergenceError as exc:
        verdict = f"clear failure: {exc}"
    print(f"ended after {time.perf_counter() - start:.1f} s wall, {time.process_time() - c:.1f} s CPU; {verdict}")


if __name__ == "__main__":
    main()

"""Where the CPU time of one sweep step goes: cProfile plus IPOPT's own per-function timers.

    python scripts/profile_step.py [STRUCTURE [AERO [OPTIONS]]]
        OPTIONS: comma list of jit, condensed, intervals=N (default: none)

The benchmark point of ``casrotor bench`` (mu = 0.3, alpha_s = 16 deg, theta0 = 3 deg, the five
midpoint spanwise stations), default collocation mesh of the theory. A cold point is solved
first (not profiled); then the step mu + 0.01 from that orbit is run under cProfile and its
CPU seconds, IPOPT iterations and the solver's t_proc_* / t_wall_* statistics are printed,
followed by the 25 largest cumulative entries of the profile. Default: the largest model,
modified-flap-lag-torsion with dynamic stall.
"""

import cProfile
import io
import pstats
import sys
import time

from casrotor.blade.defaults import default_collocation
from casrotor.blade.model import SpanwiseMesh
from casrotor.blade.spec import BladeSpec
from casrotor.blade.stability import stability_point
from casrotor.rotor import load_rotor
from casrotor.rotor.operating import OperatingPoint


def parse_options(text: str) -> dict:
    out = {}
    for item in filter(None, text.split(",")):
        key, _, value = item.partition("=")
        out[key] = int(value) if value else True
    return out


def solver_timers(method, problem) -> dict:
    """IPOPT's per-function timing statistics of the method's last solve (CPU t_proc_*)."""
    if method.condensed:
        from casrotor.periodic.condensed_solve import condensed_solver
        solver = condensed_solver(method, problem)[0]
    else:
        solver = method.solver(problem)[0]
    st = solver.stats()
    return {k: (v, st.get("n_call_" + k[7:], "")) for k, v in st.items() if k.startswith("t_proc_")}


def main(structure="modified-flap-lag-torsion", aero="dynamic-stall", options=""):
    opts = parse_options(options)
    rotor = load_rotor()
    blade = BladeSpec(structure, aero, mesh=SpanwiseMesh(5, 1))
    op = OperatingPoint.from_degrees(mu=0.3, alpha_s_deg=16.0, theta0_deg=3.0)
    op2 = OperatingPoint.from_degrees(mu=0.31, alpha_s_deg=16.0, theta0_deg=3.0)
    method = default_collocation(aero, **opts)
    t = time.process_time()
    cold = stability_point(rotor, op, blade, method=method)
    print(f"{structure} {aero} {method.describe()} {opts}: cold {time.process_time() - t:.2f} s CPU, "
          f"lag damping {cold.lag_mode.damping_per_s!r} 1/s", flush=True)
    prof = cProfile.Profile(time.process_time)   # CPU seconds, not wall
    t = time.process_time()
    prof.enable()
    step = stability_point(rotor, op2, blade, method=method, guess=cold.orbit)
    prof.disable()
    cpu = time.process_time() - t
    print(f"step mu 0.31: {cpu:.3f} s CPU, {step.orbit.stats['iterations']} IPOPT iterations, "
          f"lag damping {step.lag_mode.damping_per_s!r} 1/s")
    from casrotor.blade.point import blade_model, periodic_problem
    problem = periodic_problem(blade_model(rotor, blade), op2)
    timers = solver_timers(method, problem)
    for key, (sec, calls) in sorted(timers.items(), key=lambda kv: -kv[1][0]):
        print(f"  {key:28s} {sec:8.4f} s  calls {calls}")
    solve = pstats.Stats(prof).stats
    inside = [v[3] for k, v in solve.items() if k[2] == "solve" and "periodic" in k[0]]
    if inside:
        rest = inside[0] - sum(sec for sec, _ in timers.values())
        print(f"  IPOPT solve {inside[0]:.3f} s CPU; outside the NLP functions (IPOPT + linear solver, "
              f"callbacks' Python): {rest:.3f} s")
    buf = io.StringIO()
    pstats.Stats(prof, stream=buf).sort_stats("cumulative").print_stats(25)
    print(buf.getvalue())


if __name__ == "__main__":
    main(*sys.argv[1:])

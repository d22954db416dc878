"""One cold rigid-blade ONERA point at the default 5 x 3 mesh and the dynamic-stall iteration
limit, by the full transcription or the condensed form: CPU seconds, iterations, damping.

    python scripts/condensed_cold_check.py MU THETA0_DEG CONDENSED(0|1)

Measured (23 Dec 2026, one core free): mu 0.4, theta0 10 (does not converge): full 39.6 s CPU to
its 15-iteration limit, condensed 132 s CPU to the IPOPT CPU budget after 6 iterations with NaN
warnings; mu 0.3, theta0 3: full 23.3 s / 7 iterations, condensed 21.1 s / 6, damping equal to
6e-13. The reason casrotor.periodic.collocation.CONDENSED_MAX_COST["vm"] is None.
"""
import os
os.environ.setdefault("OMP_NUM_THREADS", "1")
import sys
import time

import numpy as np
from casrotor.rotor import load_rotor
from casrotor.rotor.operating import OperatingPoint
from casrotor.blade.spec import BladeSpec
from casrotor.blade.stability import stability_point
from casrotor.blade.defaults import default_collocation
from casrotor.blade.solve_budgets import default_max_iter
mu, th, condensed = float(sys.argv[1]), float(sys.argv[2]), sys.argv[3] == "1"
rotor = load_rotor()
op = OperatingPoint(mu=mu, alpha_s=np.radians(16), theta0=np.radians(th))
m = default_collocation("dynamic-stall", condensed=condensed, max_iter=default_max_iter("dynamic-stall", "collocation"))
t = time.process_time()
try:
    r = stability_point(rotor, op, BladeSpec(aero="dynamic-stall"), method=m)
    print("condensed" if condensed else "full", mu, th, repr(r.lag_mode.damping_per_s), r.orbit.stats.get("iterations"), round(time.process_time() - t, 1), "s CPU")
except Exception as e:
    print("condensed" if condensed else "full", mu, th, "FAILED", str(e)[:120], round(time.process_time() - t, 1), "s CPU")

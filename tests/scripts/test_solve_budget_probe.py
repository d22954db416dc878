"""scripts/solve_budget_probe.py, the probe behind the iteration limits of
casrotor.blade.solve_budgets (docs/validation.md, "Iteration limit of the dynamic-stall
theories"): cold points and a warm continuation on the rigid blade with linear aerodynamics
(about a second each), every solve listed with its iteration count."""

import re

LINE = re.compile(r"^(cold|warm) mu ([0-9.]+), .*solves \[(\d+)/[0-9.]+s\].*; converged, lag ([-+][0-9.]+) 1/s$")


def rows(stdout):
    return [LINE.match(s).groups() for s in stdout.splitlines()[1:]]


def test_cold_points_and_a_warm_continuation(run_script):
    cold = run_script("solve_budget_probe.py", "rigid-flap-lag", "linear", "0.2,3,16", "0:0.2:0.1x3")
    assert cold.returncode == 0, cold.stderr
    assert "max_iter 200" in cold.stdout.splitlines()[0]   # the theory's default limit
    c = rows(cold.stdout)
    assert [(k, float(mu)) for k, mu, _, _ in c] == [("cold", 0.2), ("cold", 0.0), ("cold", 0.1), ("cold", 0.2)]
    warm = run_script("solve_budget_probe.py", "rigid-flap-lag", "linear", "0:0.2:0.1x3", "--warm")
    assert warm.returncode == 0, warm.stderr
    w = rows(warm.stdout)
    assert [(k, float(mu)) for k, mu, _, _ in w] == [("cold", 0.0), ("warm", 0.1), ("warm", 0.2)]
    assert all(0 < int(it) <= 200 for _, _, it, _ in c + w)
    # the warm continuation ends on the branch the cold solve finds: the same damping as printed
    # (5 decimals; both solves converge to the IPOPT tolerance, far below that)
    assert w[-1][3] == c[0][3]

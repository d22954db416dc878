"""The fallback ladder: a point that fails cold converges through it (to the same damping as a
direct solve with enough iterations), and one made impossible fails with a clear error naming
the point and every strategy tried.

The difficulty is made with the iteration budget: at mu = 0.55, theta0 = 6 deg, alpha_s = 16 deg
a cold collocation solve needs 6 IPOPT iterations, hover needs 4 and each mu step of the
continuation fewer, so a budget of 4 fails directly and succeeds by continuation in mu."""

import pytest

from casrotor.errors import ConvergenceError
from casrotor.rotor.operating import OperatingPoint
from casrotor.periodic.collocation import Collocation
from casrotor.sweep.robust import robust_point
from casrotor.rotor import load_rotor
from casrotor.blade.stability import stability_point

ROTOR = load_rotor()
OP = OperatingPoint.from_degrees(mu=0.55, alpha_s_deg=16.0, theta0_deg=6.0)


def test_point_failing_cold_converges_through_the_ladder():
    mesh = dict(intervals=16, degree=3)
    with pytest.raises(ConvergenceError):
        stability_point(ROTOR, OP, method=Collocation(max_iter=4, **mesh))
    log = []
    res = robust_point(ROTOR, OP, method=Collocation(max_iter=4, **mesh), log=log)
    assert res.accuracy["strategy"].startswith("continuation in mu")
    assert log[0].startswith("direct:") and "did not converge" in log[0]
    direct = stability_point(ROTOR, OP, method=Collocation(**mesh))
    assert res.lag_mode.damping_per_s == pytest.approx(direct.lag_mode.damping_per_s, abs=1e-8)


def test_impossible_point_fails_with_a_clear_error():
    # escalated to 2 iterations only: still fewer than the cold solve's 6
    with pytest.raises(ConvergenceError) as info:
        robust_point(ROTOR, OP, method=Collocation(max_iter=1, intervals=12, degree=2), homotopy_steps=2,
                     escalated_max_iter=2)
    message = str(info.value)
    assert "mu = 0.550, theta0 = 6.00 deg, alpha_s = 16.00 deg" in message
    for strategy in ("direct", "continuation in mu", "continuation in theta0", "direct with 2 iterations",
                     "other method"):
        assert strategy in message


def test_the_ladder_escalates_the_iteration_limit_where_that_makes_it_converge():
    """With 1 iteration every continuation step fails (hover alone needs 4); the rung that
    raises the limit (to the default 200) converges the cold solve, to the direct damping."""
    mesh = dict(intervals=12, degree=2)
    log = []
    res = robust_point(ROTOR, OP, method=Collocation(max_iter=1, **mesh), homotopy_steps=2, log=log)
    assert res.accuracy["strategy"] == "direct with 200 iterations"
    assert [line.split(":")[0] for line in log[:3]] == ["direct", "continuation in mu from 0 (2 steps)",
                                                        "continuation in theta0 from 0 (2 steps)"]
    direct = stability_point(ROTOR, OP, method=Collocation(**mesh))
    assert res.lag_mode.damping_per_s == pytest.approx(direct.lag_mode.damping_per_s, abs=1e-8)


def test_the_ladder_stops_when_its_time_budget_is_spent(monkeypatch):
    """Every rung fails after 0.2 s (a stand-in solve); with a 0.5 s budget the ladder stops
    before the last rungs and says so, and each collocation solve carries IPOPT's
    max_wall_time (a third of the budget for the direct rung, the budget for the others)."""
    import time

    from casrotor.sweep import robust

    seen = []

    def slow_failure(rotor, op, blade, method=None, guess=None):
        seen.append(method)
        time.sleep(0.2)
        raise ConvergenceError("stand-in failure")

    monkeypatch.setattr(robust, "stability_point", slow_failure)
    start = time.perf_counter()
    with pytest.raises(ConvergenceError, match=r"time budget of 0.5 s used up after \d+ s, not finished or not tried: .*other method") as info:
        robust_point(ROTOR, OP, method=Collocation(intervals=12, degree=2), budget_s=0.5)
    # at most the solves started before 0.5 s, each 0.2 s (plus scheduling on a loaded machine)
    assert 2 <= len(seen) <= 3 and time.perf_counter() - start < 5.0
    # the cold direct rung gets a third of the budget, the others all of it
    assert seen[0].ipopt["ipopt.max_wall_time"] == pytest.approx(robust.DIRECT_SHARE * 0.5)
    assert all(m.ipopt["ipopt.max_wall_time"] == 0.5 for m in seen[1:])
    assert "direct: stand-in failure" in str(info.value)


def test_a_solve_that_runs_past_the_budget_is_stopped(monkeypatch):
    """A rung that would run for a minute (a stand-in for a slow shooting solve) is stopped
    when the budget ends, and the ladder answers with a clear failure."""
    import signal
    import time

    from casrotor.sweep import robust

    def endless(rotor, op, blade, method=None, guess=None):
        time.sleep(60.0)

    monkeypatch.setattr(robust, "stability_point", endless)
    start = time.perf_counter()
    with pytest.raises(ConvergenceError, match=r"time budget of 0.5 s used up .*not finished or not tried: direct"):
        robust_point(ROTOR, OP, method=Collocation(intervals=12, degree=2), budget_s=0.5)
    assert time.perf_counter() - start < 10.0  # instead of 60 s per rung
    assert signal.getsignal(signal.SIGALRM) in (signal.SIG_DFL, None) and signal.getitimer(signal.ITIMER_REAL) == (0.0, 0.0)

"""The same branches give identical results serially, in spawned processes and on Dask."""

import os

import pytest

from casrotor.errors import InputError
from casrotor.sweep.executors import DaskExecutor, ProcessExecutor, SerialExecutor, make_executor
from casrotor.seed import FigureSettings, solve_branch

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def small_sweep():
    """Two rigid-blade branches (theta0 = 0 and 3 deg), three advance ratios each."""
    s = FigureSettings.quick(branches=(("rigid-flap-lag", "linear"),), mus=(0.0, 0.25, 0.5))
    return s.branch_specs()


def numbers(outcomes):
    """Everything numeric that a run produces, per branch and point (no timings, no pids)."""
    out = []
    for o in outcomes:
        for p in o["points"]:
            out.append((o["spec"]["analysis"], o["spec"]["theta0_deg"], p["mu"], p["converged"],
                        p["thrust_coefficient"], p["periodicity_residual"],
                        tuple((m["label"], m["damping_per_s"], m["frequency_per_rev"]) for m in p["modes"])))
    return out


@pytest.fixture(scope="module")
def serial():
    specs = small_sweep()
    seen = []
    res = SerialExecutor().run(solve_branch, specs, on_result=lambda i, r: seen.append(i))
    assert seen == list(range(len(specs)))
    assert all(p["converged"] for o in res for p in o["points"])
    return specs, numbers(res)


def test_processes_give_identical_results(serial):
    specs, ref = serial
    seen = []
    with make_executor("processes", workers=2) as ex:
        assert isinstance(ex, ProcessExecutor)
        res = ex.run(solve_branch, specs, on_result=lambda i, r: seen.append(i))
    assert sorted(seen) == list(range(len(specs)))
    assert numbers(res) == ref          # bit-for-bit, in task order
    assert len({o["pid"] for o in res}) >= 1 and all(o["pid"] != os.getpid() for o in res)


def test_dask_local_cluster_gives_identical_results(serial, monkeypatch):
    distributed = pytest.importorskip("distributed", reason="optional extra 'distributed' not installed")
    specs, ref = serial
    monkeypatch.setenv("PYTHONPATH", ROOT + os.pathsep + os.environ.get("PYTHONPATH", ""))
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                                  dashboard_address=None) as cluster:
        with make_executor(scheduler=cluster.scheduler_address) as ex:
            assert isinstance(ex, DaskExecutor)
            assert ex.describe()["workers"] == 1
            res = ex.run(solve_branch, specs)
    assert numbers(res) == ref


def test_bad_executor_choices():
    with pytest.raises(InputError, match="unknown executor"):
        make_executor("threads")
    with pytest.raises(InputError, match="scheduler address"):
        make_executor("dask")
    with pytest.raises(InputError, match="positive integer"):
        make_executor("processes", workers=0)
    assert SerialExecutor().run(solve_branch, []) == []
    assert ProcessExecutor(1).run(solve_branch, []) == []


def test_missing_distributed_is_a_clear_input_error(monkeypatch):
    import builtins
    real = builtins.__import__

    def fake(name, *a, **k):
        if name == "distributed" or name.startswith("distributed."):
            raise ImportError("no distributed here")
        return real(name, *a, **k)

    monkeypatch.setattr(builtins, "__import__", fake)
    with pytest.raises(InputError, match="pip install"):
        make_executor(scheduler="tcp://127.0.0.1:1")


def test_unreachable_scheduler_is_a_clear_input_error():
    pytest.importorskip("distributed", reason="optional extra 'distributed' not installed")
    with pytest.raises(InputError, match="cannot connect"):
        DaskExecutor("tcp://127.0.0.1:9", timeout=1.0)


def test_interrupted_process_run_stops_its_workers_at_once():
    """A failure while branches run (here: the result callback raises after the first,
    short task) terminates the pool instead of waiting for the 60 s task."""
    import time

    calls = []

    def on_result(i, value):
        calls.append(i)
        raise RuntimeError("stop")

    start = time.perf_counter()
    with pytest.raises(RuntimeError, match="stop"):
        ProcessExecutor(2).run(time.sleep, [0.05, 60.0], on_result=on_result)
    # spawning two interpreters takes a few seconds here; waiting would take 60
    assert time.perf_counter() - start < 30.0
    assert calls == [0]


def _worker_pid(_task):
    return os.getpid()


def test_workers_are_recycled_after_max_tasks_per_worker():
    """max_tasks_per_worker = 1 on one worker: every task in a fresh process (so a long study's
    caches are dropped with the process); without it, one process serves them all."""
    recycled = ProcessExecutor(1, max_tasks_per_worker=1).run(_worker_pid, range(3))
    kept = ProcessExecutor(1).run(_worker_pid, range(3))
    assert len(set(recycled)) == 3 and len(set(kept)) == 1
    assert ProcessExecutor(1, max_tasks_per_worker=2).describe()["max_tasks_per_worker"] == 2
    for bad in (0, -1, 1.5):
        with pytest.raises(InputError, match="max_tasks_per_worker"):
            ProcessExecutor(1, max_tasks_per_worker=bad)

"""Run independent tasks (one continuation branch each) serially, in local processes, or on a
Dask cluster, with the same results whichever runs them.

    with make_executor("processes", workers=2) as ex:
        outcomes = ex.run(solve_branch, specs, on_result=lambda i, out: ...)

``run(fn, tasks, on_result=None)`` returns ``[fn(t) for t in tasks]`` in task order;
``on_result(index, result)`` is called in the parent as each task finishes (in completion
order), e.g. to write partial output. ``fn`` and the tasks must be picklable (``fn`` a
module-level function); results should be plain data.

Why processes and never threads: IPOPT instances run concurrently in threads of one process
have crashed for others (reference.md section 5). The local pool therefore uses a
``ProcessPoolExecutor`` with the *spawn* start method (a fresh interpreter per worker, no
forked CasADi or BLAS state). On Dask, tasks run in worker threads; start workers with one
thread each (``dask worker ADDRESS --nthreads 1 --nworkers N``). As a second guard, tasks
submitted through :func:`run_exclusive` hold a process-wide lock, so two threads of one worker
process never solve at the same time even if a worker has several threads.

``distributed`` is an optional extra (``pip install casrotor[dask]``), imported only when a
scheduler address is given.
"""

from __future__ import annotations

import os
import threading
from concurrent.futures import ProcessPoolExecutor, as_completed
from multiprocessing import get_context

from casrotor import interrupts
from casrotor.errors import InputError

KINDS = ("serial", "processes", "dask")
_SOLVE_LOCK = threading.Lock()


def _terminate_workers(pool) -> None:
    """Terminate a ProcessPoolExecutor's worker processes (Python 3.11 has no public call for
    it; 3.14's terminate_workers does the same) and shut the pool down without waiting."""
    for proc in list((getattr(pool, "_processes", None) or {}).values()):
        proc.terminate()
    pool.shutdown(wait=False, cancel_futures=True)


def run_exclusive(fn, task):
    """Call ``fn(task)`` holding the process-wide solve lock (one solve per process at a time)."""
    with _SOLVE_LOCK:
        return fn(task)


class _Executor:
    """What every executor shares: ``close`` (nothing to release unless overridden) and use as
    a context manager that closes on exit."""

    def close(self):
        pass

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()


class SerialExecutor(_Executor):
    """Everything in this process, one task after the other (reference and debugging)."""

    kind = "serial"
    workers = 1

    def run(self, fn, tasks, on_result=None):
        out = []
        for i, task in enumerate(tasks):
            res = run_exclusive(fn, task)
            out.append(res)
            if on_result is not None:
                on_result(i, res)
        return out

    def describe(self) -> dict:
        return {"kind": self.kind, "workers": 1}



class ProcessExecutor(_Executor):
    """A pool of ``workers`` spawned processes (default: number of CPUs, at most the number of
    tasks). Each worker builds its CasADi models once and reuses them for the tasks it gets.

    max_tasks_per_worker: replace a worker by a fresh process after that many tasks (None: never).
    The model and solver caches (casrotor.periodic.cache) are bounded in entries, not bytes: a
    worker that solved 230 branches of different variant rotors of the elastic assumption study
    held 12 GB (RSS, session 7), so a long study over many rotors recycles its workers."""

    kind = "processes"

    def __init__(self, workers: int | None = None, max_tasks_per_worker: int | None = None):
        if workers is not None and (not isinstance(workers, int) or workers < 1):
            raise InputError(f"workers must be a positive integer, got {workers!r}")
        if max_tasks_per_worker is not None and (not isinstance(max_tasks_per_worker, int)
                                                 or max_tasks_per_worker < 1):
            raise InputError(f"max_tasks_per_worker must be a positive integer, got {max_tasks_per_worker!r}")
        self.workers = workers
        self.max_tasks_per_worker = max_tasks_per_worker

    def run(self, fn, tasks, on_result=None):
        tasks = list(tasks)
        if not tasks:
            return []
        n = self.workers or os.cpu_count() or 1
        n = max(1, min(n, len(tasks)))
        out = [None] * len(tasks)
        interrupts.used_worker_pool()
        # workers ignore SIGINT: a terminal's Ctrl-C reaches the whole process group, and the
        # parent alone decides (it terminates them below), so no worker prints a traceback
        with ProcessPoolExecutor(max_workers=n, mp_context=get_context("spawn"),
                                 initializer=interrupts.ignore_in_worker,
                                 max_tasks_per_child=self.max_tasks_per_worker) as pool:
            futures = {pool.submit(run_exclusive, fn, t): i for i, t in enumerate(tasks)}
            try:
                for fut in as_completed(futures):
                    i = futures[fut]
                    out[i] = fut.result()
                    if on_result is not None:
                        on_result(i, out[i])
            except BaseException:
                # interrupted (Ctrl-C, SIGTERM via the CLI) or a callback failed: stop the
                # workers now instead of letting the pool's exit wait for running branches
                # (minutes for dynamic stall); finished branches are already on disk. The
                # queued futures are cancelled by the pool's own shutdown (cancel_futures),
                # not here: a future cancelled from this thread stays in the pool's table, and
                # its management thread then fails on it as it marks the pool broken
                # (InvalidStateError, a thread traceback after "casrotor: interrupted").
                _terminate_workers(pool)
                raise
        return out

    def describe(self) -> dict:
        return {"kind": self.kind, "workers": self.workers or os.cpu_count() or 1,
                "start_method": "spawn", "max_tasks_per_worker": self.max_tasks_per_worker}



def _import_distributed():
    try:
        import distributed
    except ImportError:
        raise InputError("--scheduler needs the optional package 'distributed' "
                         "(pip install 'casrotor[dask]' or pip install distributed)") from None
    return distributed


class DaskExecutor(_Executor):
    """Tasks on the Dask cluster whose scheduler is at ``address`` (e.g. tcp://host:8786), or
    on an existing ``distributed.Client`` passed as ``client``. The workers need casrotor
    importable (installed, or the checkout on their PYTHONPATH) and should have one thread
    each."""

    kind = "dask"

    def __init__(self, address: str | None = None, *, client=None, timeout: float = 30.0):
        distributed = _import_distributed()
        self.address = address
        self._own = client is None
        if client is None:
            if not address or not isinstance(address, str):
                raise InputError("a Dask scheduler address is needed, e.g. tcp://127.0.0.1:8786")
            try:
                client = distributed.Client(address, timeout=timeout, set_as_default=False)
            except (OSError, TimeoutError) as exc:
                raise InputError(f"cannot connect to the Dask scheduler at {address!r}: {exc}") from None
        self.client = client
        self._as_completed = distributed.as_completed

    @property
    def workers(self) -> int:
        try:
            return len(self.client.scheduler_info().get("workers", {}))
        except Exception:  # pragma: no cover - informational only
            return 0

    def run(self, fn, tasks, on_result=None):
        tasks = list(tasks)
        if not tasks:
            return []
        futures = [self.client.submit(run_exclusive, fn, t, pure=False) for t in tasks]
        index = {f.key: i for i, f in enumerate(futures)}
        out = [None] * len(tasks)
        try:
            for fut in self._as_completed(futures, loop=self.client.loop):
                i = index[fut.key]
                out[i] = fut.result()
                if on_result is not None:
                    on_result(i, out[i])
        except BaseException:
            self.client.cancel(futures)
            raise
        return out

    def describe(self) -> dict:
        return {"kind": self.kind, "scheduler": self.address or str(self.client.scheduler.address),
                "workers": self.workers}

    def close(self):
        if self._own:
            self.client.close()



def make_executor(kind: str = "processes", *, workers: int | None = None, scheduler: str | None = None):
    """Executor by name: "serial", "processes" (default) or "dask" (needs ``scheduler``). A
    scheduler address implies "dask"."""
    if scheduler is not None:
        return DaskExecutor(scheduler)
    if kind == "serial":
        return SerialExecutor()
    if kind == "processes":
        return ProcessExecutor(workers)
    if kind == "dask":
        raise InputError("the dask executor needs a scheduler address (--scheduler ADDRESS)")
    raise InputError(f"unknown executor {kind!r}; choose from {', '.join(KINDS)}")

"""Run one measurement in a fresh process against a checkout, and time it.

A worker is ``sys.executable -c BOOT <bench folder> <module> <spec JSON>``. BOOT registers this
folder as a private package ``_casrotor_bench`` *without* running casrotor/bench/__init__.py
and imports ``_casrotor_bench.<module>``, so the worker code always comes from the casrotor
that runs the driver while ``import casrotor`` inside it comes from the measured tree
(:func:`import_from`). A worker module may therefore import only the standard library and its
siblings (relative imports) at top level, and casrotor inside its functions; it defines
``worker(spec) -> dict``. That is how ``--tree`` measures old checkouts that predate this
package (they had a flat layout and only scripts/benchmark.py), as long as they have the API
:class:`casrotor.bench.tree_api.TreeAPI` calls.

Each (case, method) gets its own process so that "cold" is really cold and the peak resident
memory (getrusage ru_maxrss: C++ allocations included, unlike tracemalloc) is that case's.
The workers run with OPENBLAS_NUM_THREADS = OMP_NUM_THREADS = ``blas_threads`` (default 1;
``default`` leaves the environment alone): with NumPy's threaded OpenBLAS, small LAPACK calls
made right after a CasADi/IPOPT solve were measured up to 450x slower on a 2-core machine
(docs/performance.md). CASROTOR_JIT is removed from their environment: whether a case is
compiled is the worker's explicit ``jit=`` argument, never an inherited variable.

Only the standard library is imported here, so a worker's ``import_rss_mb`` is measured
before CasADi is loaded.
"""

from __future__ import annotations

import importlib
import json
import os
import subprocess
import sys
import time
from pathlib import Path

BENCH_DIR = Path(__file__).resolve().parent
PACKAGE = "_casrotor_bench"  # the private name the worker loads this folder under

BOOT = ("import importlib, sys, types\n"
        f"pkg = types.ModuleType({PACKAGE!r})\n"
        "pkg.__path__ = [sys.argv[1]]\n"
        f"sys.modules[{PACKAGE!r}] = pkg\n"
        f"importlib.import_module({PACKAGE!r} + '.harness').serve(sys.argv[2], sys.argv[3])\n")


def peak_rss_mb() -> float:
    """Peak resident memory of this process [MB] (Linux: ru_maxrss is in kB)."""
    import resource
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def timed(fn):
    """(fn(), wall seconds, CPU seconds of this process): CPU time is the cost measure on a
    shared machine, where wall time is inflated by other load."""
    w, c = time.perf_counter(), time.process_time()
    out = fn()
    return out, time.perf_counter() - w, time.process_time() - c


def default_tree() -> str:
    """The directory the running casrotor package was imported from (checkout or site-packages)."""
    return str(BENCH_DIR.parents[1])


def import_from(tree: str) -> None:
    """Make ``import casrotor`` (and its ``models`` folder) come from the checkout ``tree``.

    ``tree`` goes first on sys.path. An editable install of casrotor also adds a meta-path
    finder that maps ``casrotor.models`` to *its* checkout's models/ (pyproject's package-dir);
    it is dropped, so that the tree's loader falls back to ``<tree>/models`` as in any plain
    checkout instead of reading the installed checkout's rotor file."""
    sys.path.insert(0, tree)
    sys.meta_path[:] = [f for f in sys.meta_path
                        if not getattr(f, "__module__", "").startswith("__editable___casrotor")]


def serve(module: str, spec_json: str) -> None:
    """Entry of the worker process: ``<module>.worker(spec)`` on the spec's tree, printed as one
    ``RESULT {json}`` line (the driver reads the last such line; anything else is a log)."""
    spec = json.loads(spec_json)
    import_from(spec["tree"])
    worker = importlib.import_module(f"{__package__}.{module}").worker
    print("RESULT " + json.dumps(worker(spec)), flush=True)


def worker_command(module: str, spec: dict) -> list:
    """argv of a worker process: this interpreter booting ``module`` of this folder (see BOOT)."""
    return [sys.executable, "-c", BOOT, str(BENCH_DIR), module, json.dumps(spec)]


def worker_env(tree: str, blas_threads: str = "1") -> dict:
    """Environment of a worker: ``tree`` first on PYTHONPATH, BLAS threads pinned unless
    'default', no CASROTOR_JIT (see the module docstring)."""
    env = {k: v for k, v in os.environ.items() if k != "CASROTOR_JIT"}
    env["PYTHONPATH"] = os.pathsep.join([tree] + ([env["PYTHONPATH"]] if env.get("PYTHONPATH") else []))
    if blas_threads != "default":
        env |= {"OPENBLAS_NUM_THREADS": blas_threads, "OMP_NUM_THREADS": blas_threads}
    return env


def run_worker(module: str, spec: dict, timeout: float, blas_threads: str = "1") -> dict:
    """``<module>.worker(spec)`` in a fresh process on ``spec["tree"]`` (default: the running
    casrotor's). Returns its result, or ``spec | {"error": ...}`` (timeout, or the last line of
    the worker's stderr) so that a failed case is a row, not a crash of the driver."""
    spec = spec | {"tree": spec.get("tree") or default_tree(),
                   # a failed case's row names its inflow too (casrotor.bench.report.CSV_FIELDS)
                   "inflow": spec.get("inflow", "uniform"), "blades": spec.get("blades", 1)}
    try:
        res = subprocess.run(worker_command(module, spec), capture_output=True, text=True,
                             timeout=timeout, env=worker_env(spec["tree"], blas_threads))
    except subprocess.TimeoutExpired:
        return spec | {"error": f"timeout {timeout:.0f} s"}
    for line in reversed(res.stdout.splitlines()):
        if line.startswith("RESULT "):
            return json.loads(line[7:])
    tail = (res.stderr or res.stdout).strip().splitlines()[-1:] or ["no output"]
    return spec | {"error": tail[0][:200]}


def check_tree(text) -> str:
    """``--tree`` value -> absolute checkout path (default: the running casrotor's); InputError
    unless it holds casrotor/__init__.py."""
    from casrotor.errors import InputError
    if text is None:
        return default_tree()
    tree = Path(text).expanduser().resolve()
    if not (tree / "casrotor" / "__init__.py").is_file():
        raise InputError(f"--tree {text!r} has no casrotor/__init__.py")
    return str(tree)


def machine_line() -> str:
    """Host, CPUs, load average and library versions: the context a timing needs to be read."""
    import platform

    import casadi
    import numpy
    return (f"{platform.node()} {platform.machine()}, {os.cpu_count()} cpus, load average "
            f"{os.getloadavg()[0]:.1f}; python {platform.python_version()}, casadi {casadi.__version__}, "
            f"numpy {numpy.__version__}")

"""SIGTERM stops ``scripts/assumption_study.py`` and its worker processes, and the branches
finished by then are on disk, whole, for ``--resume``. Before the script handled signals (casrotor.interrupts
through the sweep executor), a SIGTERM to it left its workers solving: the session that ran the
elastic study had to kill them by hand. Real subprocesses; the helpers are those of the sweep's
interrupt tests."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest



def _sweep_interrupt_helpers():
    """The process helpers (children, wait_for) and the stop bound of the sweep's interrupt
    tests, loaded from their file (tests/ is not a package)."""
    import importlib.util
    path = Path(__file__).resolve().parents[1] / "sweep" / "test_interrupts.py"
    spec = importlib.util.spec_from_file_location("sweep_interrupt_helpers", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


_h = _sweep_interrupt_helpers()
STOP_BOUND_S, children, wait_for = _h.STOP_BOUND_S, _h.children, _h.wait_for

pytestmark = [pytest.mark.skipif(not hasattr(signal, "SIGKILL"), reason="needs POSIX signals"),
              pytest.mark.skipif(not os.path.isdir("/proc"), reason="needs /proc")]

SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "assumption_study.py"
# the rigid study's linear branches at four mu on a 12-interval mesh: about 40 branches of a
# second or two each, so the run is still going when the signal comes (asserted)
ARGS = ["--quick", "--no-sensitivities", "--samples", "0", "--intervals", "12", "--workers", "2"]


def test_sigterm_stops_the_study_and_its_workers_and_resume_reuses_the_finished(tmp_path):
    out = tmp_path / "study"
    proc = subprocess.Popen([sys.executable, str(SCRIPT), "--out", str(out)] + ARGS, cwd=tmp_path,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True, env=os.environ | {"OMP_NUM_THREADS": "1"})
    tasks = out / "tasks"
    assert wait_for(lambda: tasks.is_dir() and any(tasks.iterdir()), proc), "no branch finished"
    workers = children(proc.pid)
    assert proc.poll() is None, "the study finished before it could be interrupted"
    t0 = time.perf_counter()
    proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=120)
    seconds = time.perf_counter() - t0
    print(f"assumption study: SIGTERM to exit {seconds:.2f} s, {len(workers)} child process(es)")
    assert proc.returncode == 143, err
    assert err.strip().splitlines()[-1] == "casrotor: interrupted" and "Traceback" not in err
    assert seconds < STOP_BOUND_S
    time.sleep(0.5)  # the kernel reaps the terminated workers
    alive = [p for p in workers if os.path.exists(f"/proc/{p}") and
             open(f"/proc/{p}/stat").read().rsplit(")", 1)[1].split()[0] != "Z"]
    assert not alive, f"worker processes still running: {alive}"
    kept = sorted(tasks.iterdir())
    assert kept and all(json.loads(p.read_text())["rows"] for p in kept)  # every file whole
    # what --resume reuses: --judge-only reads exactly the finished branches back (and solves
    # nothing; that a resumed run then solves only the rest is not run here, for time)
    done = subprocess.run([sys.executable, str(SCRIPT), "--out", str(out), "--judge-only"] + ARGS,
                          cwd=tmp_path, capture_output=True, text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    assert f"{len(kept)} branches reused, 0 to solve" in done.stderr

"""``casrotor bench`` (casrotor/bench/): bad options are one line and exit 2, a tiny real
run writes a CSV whose lag damping equals a direct ``stability_point`` and a PNG, and workers
import casrotor from ``--tree`` even when that tree has no benchmark module."""

import csv
import math
import subprocess
import sys
from pathlib import Path

import pytest

from casrotor.bench import cases, command, report
from casrotor.plots.benchmark import plot_benchmark
from casrotor.aero.registry import AERO_THEORIES
from casrotor.structure.registry import STRUCTURES
from casrotor.cli.main import main

ROOT = Path(__file__).resolve().parents[2]


def run(args, capsys):
    code = main(args)
    out = capsys.readouterr()
    return code, out.out, out.err


@pytest.mark.parametrize("args,needle", [
    (["--structures", "wobbly"], "'wobbly'"),
    (["--structures", "rigid-flap-lag,wobbly"], "'wobbly'"),
    (["--aeros", "vortex"], "'vortex'"),
    (["--methods", "collocation,magic"], "'magic'"),
    (["--methods", ","], "--methods"),
    (["--scipy-aero", "potential"], "'potential'"),
    (["--timeout", "abc"], "'abc'"),
    (["--timeout", "-5"], "'-5'"),
    (["--timeout", "inf"], "'inf'"),
    (["--blas-threads", "zero"], "'zero'"),
    (["--tree", "/no/such/tree"], "/no/such/tree"),
    (["--spanwise", "fine"], "'fine'"),
])
def test_bad_options_give_one_line_and_exit_2(args, needle, tmp_path, capsys):
    code, out, err = run(["bench", *args, "--csv", str(tmp_path / "b.csv")], capsys)
    assert code == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("casrotor: error:") and needle in lines[0], err
    assert not (tmp_path / "b.csv").exists()          # nothing was run


def test_tiny_run_matches_a_direct_stability_point(tmp_path, capsys):
    from casrotor.rotor.operating import OperatingPoint
    from casrotor.periodic.collocation import Collocation
    from casrotor.rotor import load_rotor
    from casrotor.blade.model import SpanwiseMesh
    from casrotor.blade.spec import BladeSpec
    from casrotor.blade.stability import stability_point

    csv_path, png = tmp_path / "bench.csv", tmp_path / "bench.png"
    code, out, err = run(["bench", "--structures", "rigid-flap-lag", "--aeros", "linear",
                          "--methods", "collocation", "--csv", str(csv_path), "--plot", str(png)], capsys)
    assert code == 0, err
    assert f"CSV: {csv_path}" in out and f"plot: {png}" in out
    with open(csv_path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert list(rows[0]) == report.CSV_FIELDS
    assert len(rows) == 1 and rows[0]["error"] == ""
    row = rows[0]
    assert (row["structure"], row["aero"], row["method"], row["n_x"]) == ("rigid-flap-lag", "linear", "collocation", "4")
    assert (row["inflow"], row["blades"]) == ("uniform", "1")   # the isolated blade
    lag = float(row["lag_damping_per_s"])
    assert math.isfinite(lag) and lag != 0.0
    assert float(row["cold_s"]) > 0 and float(row["step_s"]) > 0
    direct = stability_point(load_rotor(), OperatingPoint.from_degrees(**cases.POINT),
                             BladeSpec("rigid-flap-lag", "linear", SpanwiseMesh(5, 1)),   # the bench's pinned mesh
                             method=Collocation())
    assert abs(lag - direct.lag_mode.damping_per_s) < 1e-8
    assert png.stat().st_size > 1000


def test_worker_imports_casrotor_from_a_tree_without_benchmark_module(tmp_path):
    """An old checkout has no casrotor/bench: the worker code still runs (it comes from this
    package) and imports that tree's casrotor -- here a stub lacking everything else."""
    (tmp_path / "casrotor").mkdir()
    (tmp_path / "casrotor" / "__init__.py").write_text("")
    r = command.run_case({"structure": "rigid-flap-lag", "aero": "linear", "method": "collocation",
                            "tree": str(tmp_path)}, timeout=120)
    assert "casrotor.rotor" in r["error"]       # the stub was imported, not the installed package


def test_plot_without_scipy_and_with_a_failed_case(tmp_path):
    rows = [{"structure": "rigid-flap-lag", "aero": "linear", "method": "collocation", "cold_s": 0.1, "step_s": 0.05},
            {"structure": "rigid-flap-lag", "aero": "linear", "method": "shooting", "error": "timeout 1 s"},
            {"structure": "flap-lag", "aero": "dynamic-stall", "method": "shooting*", "cold_s": 30.0, "step_s": 9.0}]
    plot_benchmark(rows, tmp_path / "p.png", cases.POINT)
    assert (tmp_path / "p.png").stat().st_size > 1000


def test_names_agree_with_the_command_line_choices():
    assert cases.STRUCTURES == STRUCTURES and cases.AEROS == AERO_THEORIES


def test_script_wrapper_uses_the_same_checks(tmp_path):
    res = subprocess.run([sys.executable, str(ROOT / "scripts" / "benchmark.py"), "--aeros", "vortex",
                          "--csv", str(tmp_path / "b.csv")], capture_output=True, text=True, timeout=120)
    assert res.returncode == 2 and "'vortex'" in res.stderr


def test_a_failed_case_still_writes_the_csv_and_exits_3(tmp_path, capsys):
    """A case that cannot finish (here: a 10 ms time limit) is an ERROR row and a non-zero
    exit, never a clean-looking run."""
    from casrotor.cli.main import main
    out = tmp_path / "b.csv"
    code = main(["bench", "--structures", "rigid-flap-lag", "--aeros", "linear", "--methods", "collocation",
                 "--timeout", "0.01", "--csv", str(out), "--no-plot"])
    err = capsys.readouterr().err
    assert code == 3 and "1 case(s) failed" in err
    assert "timeout" in out.read_text()


def test_spanwise_default_measures_the_theory_default_mesh(tmp_path, capsys):
    """--spanwise default: the worker solves BladeSpec's own mesh (rigid + quasisteady: 5 x 3,
    15 stations, no aerodynamic states, so the same n_x) and its damping is the direct point's."""
    from casrotor.rotor.operating import OperatingPoint
    from casrotor.periodic.collocation import Collocation
    from casrotor.rotor import load_rotor
    from casrotor.blade.spec import BladeSpec
    from casrotor.blade.stability import stability_point
    from casrotor.blade.model import SpanwiseMesh

    csv_path = tmp_path / "b.csv"
    code, _, err = run(["bench", "--structures", "rigid-flap-lag", "--aeros", "quasisteady", "--methods",
                        "collocation", "--intervals", "12", "--spanwise", "default", "--csv", str(csv_path),
                        "--no-plot"], capsys)
    assert code == 0, err
    with open(csv_path, newline="") as fh:
        (row,) = list(csv.DictReader(fh))
    direct = stability_point(load_rotor(), OperatingPoint.from_degrees(**cases.POINT),
                             BladeSpec("rigid-flap-lag", "quasisteady"), method=Collocation(intervals=12))
    seed = stability_point(load_rotor(), OperatingPoint.from_degrees(**cases.POINT),
                           BladeSpec("rigid-flap-lag", "quasisteady", SpanwiseMesh(5, 1)), method=Collocation(intervals=12))
    # same equations, same solver: equal to the IPOPT tolerance; and the mesh did change the answer
    assert abs(float(row["lag_damping_per_s"]) - direct.lag_mode.damping_per_s) < 1e-8
    assert abs(direct.lag_mode.damping_per_s - seed.lag_mode.damping_per_s) > 1e-5

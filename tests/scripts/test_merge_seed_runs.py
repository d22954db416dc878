"""scripts/merge_seed_runs.py on SYNTHETIC seed_figures.csv files: branches joined, the
aerodynamic states' rows dropped, a branch in two inputs refused (one line, exit 2) unless
--replace keeps the later one."""

import csv

from casrotor.io import write_csv
from casrotor.seed import CSV_COLUMNS


def _rows(analysis, damping, labels=("lag-1", "aero-1", "rotor aero-2", "rotor lag-1 regressing")):
    base = {c: "" for c in CSV_COLUMNS} | {
        "analysis": analysis, "structure": "rigid-flap-lag", "aero": "linear", "theta0_deg": "0.0",
        "alpha_s_deg": "16.0", "coupling": "0.0", "converged": "True", "frequency_per_rev": "0.7",
        "tracking": "ok", "method": "collocation"}
    return [base | {"mu": mu, "label": lab, "damping_per_s": damping} for mu in ("0.0", "0.1") for lab in labels]


def _read(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def test_merge_joins_branches_and_drops_aerodynamic_states(tmp_path, run_script):
    a, b, out = tmp_path / "a.csv", tmp_path / "b.csv", tmp_path / "m.csv"
    write_csv(a, _rows("rigid-flap-lag", "0.1"), CSV_COLUMNS)
    write_csv(b, _rows("flap-lag", "0.2"), CSV_COLUMNS)
    done = run_script("merge_seed_runs.py", "--out", out, a, b)
    assert done.returncode == 0, done.stderr
    rows = _read(out)
    assert {r["label"] for r in rows} == {"lag-1", "rotor lag-1 regressing"}
    assert {(r["analysis"], r["damping_per_s"]) for r in rows} == {("rigid-flap-lag", "0.1"), ("flap-lag", "0.2")}
    assert list(rows[0]) == list(CSV_COLUMNS)


def test_merge_refuses_a_branch_twice_unless_replace(tmp_path, run_script):
    a, b, out = tmp_path / "a.csv", tmp_path / "b.csv", tmp_path / "m.csv"
    write_csv(a, _rows("flap-lag", "0.1"), CSV_COLUMNS)
    write_csv(b, _rows("flap-lag", "0.3"), CSV_COLUMNS)
    refused = run_script("merge_seed_runs.py", "--out", out, a, b)
    assert refused.returncode == 2 and len(refused.stderr.strip().splitlines()) == 1
    assert "flap-lag/linear/theta0=0" in refused.stderr and not out.exists()
    kept = run_script("merge_seed_runs.py", "--replace", "--out", out, a, b)
    assert kept.returncode == 0
    assert {r["damping_per_s"] for r in _read(out)} == {"0.3"}

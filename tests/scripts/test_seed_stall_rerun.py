"""scripts/seed_stall_rerun.py without solving: --merge joins runs (a later folder's branch
replaces an earlier one's), writes the lag table and judges; --bl-as-dynamic-stall puts
Beddoes-Leishman in ONERA's place; a bad --branches value is one line, exit 2."""

import csv

from casrotor.seed.curves import CSV_COLUMNS

MUS = (0.0, 0.1)


def _write(folder, branches):
    """seed_figures.csv with one lag-1 row per (analysis, aero, theta0, mu): damping = value."""
    folder.mkdir()
    with open(folder / "seed_figures.csv", "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=CSV_COLUMNS)
        w.writeheader()
        for (analysis, aero, theta0), values in branches.items():
            for mu, d in zip(MUS, values):
                w.writerow({c: "" for c in CSV_COLUMNS} | dict(
                    analysis=analysis, structure="flap-lag-torsion", G="1.0", aero=aero,
                    theta0_deg=theta0, alpha_s_deg=16.0, coupling=0.0, rpm=1000.0, mu=mu,
                    label="lag-1", damping_per_s=d, frequency_per_rev=0.6, converged=True,
                    tracking="ok", method="collocation 40x4 legendre"))


def test_merge_replaces_later_branches_and_relabels_bl(tmp_path, run_script):
    _write(tmp_path / "a", {("flt-G1", "dynamic-stall", 0.0): (0.11, 0.12),
                            ("flt-G1", "beddoes-leishman", 0.0): (0.31, 0.32)})
    _write(tmp_path / "b", {("flt-G1", "dynamic-stall", 0.0): (0.21, 0.22)})
    r = run_script("seed_stall_rerun.py", "--merge", "a,b", "--out", "m", "--mus", "0,0.1",
                   "--collectives", "0")
    assert r.returncode == 0, r.stderr
    table = (tmp_path / "m" / "lag_table.md").read_text()
    assert "| flt-G1 | dynamic-stall | 0 | +0.2100 | +0.2200 |" in table     # b replaced a
    assert "| flt-G1 | beddoes-leishman | 0 | +0.3100 | +0.3200 |" in table
    assert (tmp_path / "m" / "fig9.png").exists() and (tmp_path / "m" / "statements.csv").exists()
    r = run_script("seed_stall_rerun.py", "--merge", "a,b", "--out", "bl", "--mus", "0,0.1",
                   "--collectives", "0", "--bl-as-dynamic-stall")
    assert r.returncode == 0, r.stderr
    table = (tmp_path / "bl" / "lag_table.md").read_text()
    assert "| flt-G1 | dynamic-stall | 0 | +0.3100 | +0.3200 |" in table     # B-L judged as ONERA
    assert "beddoes-leishman" not in table


def test_bad_branches_one_line_exit_2(tmp_path, run_script):
    r = run_script("seed_stall_rerun.py", "--out", "x", "--branches", "flt-G1")
    assert r.returncode == 2
    assert r.stderr.strip().count("\n") == 0 and "--branches" in r.stderr

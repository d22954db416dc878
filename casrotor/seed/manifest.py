"""What a seed-figure run writes besides the curves: the figures (casrotor.plots.seed_figures),
the seed statements' verdicts, the correlation with measured points (casrotor.seed.testdata)
and the manifest (versions, settings, rotor, files, correlation).
"""

from __future__ import annotations

import os
import platform
import sys
from dataclasses import asdict

from casrotor.io import write_csv, write_text
from casrotor.seed.branch import rotor_rpm
from casrotor.seed.curves import CSV_NAME, curves_from_rows, rotor_curve_sets
from casrotor.seed.settings import FigureSettings
from casrotor.seed.statements import evaluate_statements, statements_markdown

CORRELATION_COLUMNS = ("analysis", "aero", "theta0_deg", "n_measured", "n_compared",
                       "mean_abs_error_per_s", "max_abs_error_per_s", "data_slope_per_s",
                       "predicted_slope_per_s", "trend_agrees", "sources")
STATEMENT_COLUMNS = ("figure", "statement", "verdict", "evidence", "max_mesh_change_per_s")


def correlation_table(curves: dict, measured, settings: FigureSettings) -> list:
    """Correlation metrics per curve against the matching measured points."""
    from casrotor.seed.testdata import correlate, select
    rows = []
    for (key, aero, theta0), c in sorted(curves.items()):
        sub = select(measured, theta0_deg=theta0, alpha_s_deg=settings.alpha_s_deg,
                     coupling=settings.coupling, rpm=rotor_rpm(settings.rotor))
        if not len(sub):
            continue
        m = correlate(c.mu, c.damping, sub.mu, sub.damping_per_s)
        rows.append({"analysis": key, "aero": aero, "theta0_deg": theta0, "n_measured": len(sub),
                     "sources": "; ".join(sub.sources())} | m)
    return rows


def _git_state(out: dict) -> None:
    """The checkout's commit and its changed files under casrotor/ and models/, if any."""
    import subprocess
    here = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    commit = subprocess.run(["git", "rev-parse", "HEAD"], cwd=here, capture_output=True,
                            text=True, timeout=5)
    if commit.returncode == 0:
        out["git_commit"] = commit.stdout.strip()
        dirty = subprocess.run(["git", "status", "--porcelain", "--untracked-files=no", "--",
                                "casrotor", "models"], cwd=here, capture_output=True,
                               text=True, timeout=5)
        out["git_dirty_files"] = [ln[3:] for ln in dirty.stdout.splitlines() if ln.strip()]


def versions() -> dict:
    """Python, platform and library versions, and the git state of the checkout."""
    import importlib.metadata as md
    out = {"python": sys.version.split()[0], "platform": platform.platform()}
    for pkg in ("casrotor", "casadi", "numpy", "scipy", "matplotlib"):
        try:
            out[pkg] = md.version(pkg)
        except md.PackageNotFoundError:
            mod = sys.modules.get(pkg) or __import__(pkg)
            out[pkg] = getattr(mod, "__version__", "unknown")
    try:
        _git_state(out)
    except (OSError, ValueError, Exception):  # noqa: BLE001 - informational only
        pass
    return out


def _log_correlation(corr, log) -> None:
    for r in corr:
        trend = "agrees" if r["trend_agrees"] is True else "differs" if r["trend_agrees"] is False else "n/a"
        log(f"correlation {r['analysis']:<15} {r['aero']:<14} theta0 = {r['theta0_deg']:g}: "
            f"{r['n_compared']}/{r['n_measured']} points, mean |err| "
            f"{r['mean_abs_error_per_s']:.3g} 1/s, max {r['max_abs_error_per_s']:.3g} 1/s, "
            f"trend {trend}")
    if not corr:
        log("test data: no measured point matches these figures' conditions")


def finish_outputs(out_dir, settings, rows, measured=None, *, formats=("png", "pdf"), log=print) -> dict:
    """Figures, statements, correlation and a manifest skeleton from tidy rows (also used to
    re-plot an earlier CSV with new test data)."""
    from casrotor.plots.seed_figures import plot_seed_figures
    curves = curves_from_rows(rows)
    rotor_curves = rotor_curve_sets(rows)
    rpm = rotor_rpm(settings.rotor)
    files = plot_seed_figures(curves, out_dir, settings, rpm, measured, formats=formats, rotor_curves=rotor_curves)
    manifest = {"casrotor_figures": "seed Figs. 6-10 (Barwey and Gaonkar 1994)",
                "versions": versions(), "settings": asdict(settings),
                "rotor": {"file": settings.rotor or "experimental_rotor (nominal)",
                          "rpm": round(rpm, 6)},
                "files": [os.path.basename(f) for f in files] + [CSV_NAME, "manifest.json"],
                "test_data": None, "correlation": []}
    statements = evaluate_statements(curves)
    write_csv(os.path.join(out_dir, "statements.csv"), statements, STATEMENT_COLUMNS, ignore_extra=True)
    write_text(os.path.join(out_dir, "statements.md"), statements_markdown(statements))
    manifest["files"] += ["statements.csv", "statements.md"]
    manifest["statements"] = {v: sum(r["verdict"] == v for r in statements)
                              for v in sorted({r["verdict"] for r in statements})}
    for mode, mode_curves in rotor_curves.items():   # the same statements judged on each rotor lag mode
        judged = evaluate_statements(mode_curves)
        stem = "statements_rotor_" + mode.replace(" ", "_")
        write_csv(os.path.join(out_dir, stem + ".csv"), judged, STATEMENT_COLUMNS, ignore_extra=True)
        write_text(os.path.join(out_dir, stem + ".md"), statements_markdown(judged))
        manifest["files"] += [stem + ".csv", stem + ".md"]
        manifest.setdefault("rotor_statements", {})[mode] = {
            v: sum(r["verdict"] == v for r in judged) for v in sorted({r["verdict"] for r in judged})}
    if measured is not None:
        corr = correlation_table(curves, measured, settings)
        write_csv(os.path.join(out_dir, "correlation.csv"), corr, CORRELATION_COLUMNS, ignore_extra=True)
        manifest["files"].append("correlation.csv")
        manifest["test_data"] = {"file": measured.path, "points": len(measured),
                                 "sources": measured.sources()}
        manifest["correlation"] = corr
        _log_correlation(corr, log)
    return manifest


def branch_summaries(outcomes) -> list:
    """Per branch in the manifest: its key, wall times [s], converged/total points, error."""
    return [{"analysis": o["spec"]["analysis"], "aero": o["spec"]["aero"],
             "theta0_deg": o["spec"]["theta0_deg"], "wall_time_s": o["wall_time_s"],
             "converged": sum(p["converged"] for p in o["points"]),
             "points": len(o["points"]), "error": o["error"],
             "point_wall_times_s": [p["wall_time_s"] for p in o["points"]]}
            for o in outcomes]

"""The benchmark's results: the model comparison columns, the table on stdout and the CSV.

CSV columns (one line per (model, method)): times in wall seconds (``*_cpu_s``: process CPU
seconds), iterations (IPOPT or Newton), memory in MB, lag damping in 1/s and frequency in /rev,
``col_sho_diff`` = |lag damping collocation - shooting| [1/s] (scipy row: vs collocation),
``scipy_ratio`` = SciPy baseline cold wall time / this method's.
"""

from __future__ import annotations

import sys

FIELDS = ["structure", "aero", "n_x", "method", "model_s", "cold_s", "cold_cpu_s", "cold_iter",
          "warm_s", "warm_cpu_s", "warm_iter", "step_s", "step_cpu_s", "step_iter", "compile_s", "peak_rss_mb",
          "import_rss_mb", "lag_damping_per_s", "lag_frequency_per_rev", "thrust_coefficient", "error"]
# inflow: 'uniform' (the isolated blade under momentum inflow) or 'dynamic' (the whole rotor of
# `blades` blades with Pitt-Peters inflow, n_x its states): without it a rotor row is told from a
# blade row only by n_x
CSV_FIELDS = FIELDS + ["col_sho_diff", "scipy_ratio", "inflow", "blades"]

LEGEND = ("cold/warm/step: wall seconds; cpu: process seconds; it: iterations (IPOPT or Newton); RSS: peak "
          "resident memory of the (model, method) process; |col-sho|: lag damping difference collocation vs "
          "shooting (scipy row: vs collocation); /scipy: scipy cold wall time / this method's cold wall time; "
          "shooting*: tol 1e-9.")


def compare_group(group: list) -> None:
    """Add |col-sho| and the SciPy ratio to the rows of one (structure, aero) model, in place."""
    by = {r["method"].rstrip("*"): r for r in group if not r.get("error")}
    collocations = [m for m in ("collocation", "collocation-condensed", "collocation-jit", "collocation-condensed-jit")
                    if m in by]
    if "shooting" in by:
        for m in collocations:
            d = abs(by[m]["lag_damping_per_s"] - by["shooting"]["lag_damping_per_s"])
            by[m]["col_sho_diff"] = by["shooting"]["col_sho_diff"] = d
    if "scipy" in by:
        for m in (*collocations, "shooting"):
            if m in by:
                by[m]["scipy_ratio"] = by["scipy"]["cold_s"] / by[m]["cold_s"]
        ref = by.get("collocation") or by.get("shooting")
        if ref:
            by["scipy"]["col_sho_diff"] = abs(by["scipy"]["lag_damping_per_s"] - ref["lag_damping_per_s"])


def fmt(v, spec):
    """``format(v, spec)``; '-' for a missing value, str(v) for one the spec does not fit."""
    if v is None or v == "":
        return "-"
    try:
        return format(v, spec)
    except (TypeError, ValueError):
        return str(v)


def print_head(hdr: str, stream) -> None:
    """A table's header line and a rule under it."""
    print(hdr, file=stream)
    print("-" * len(hdr), file=stream)


def print_table(rows, stream=None):
    """The fixed-width results table (one line per (model, method))."""
    stream = stream or sys.stdout
    hdr = (f"{'structure':<26} {'aero':<13} {'n_x':>3} {'method':<25} {'cold s':>8} {'cpu':>7} {'it':>3} "
           f"{'warm s':>7} {'cpu':>6} {'it':>3} {'step s':>7} {'cpu':>6} {'it':>3} {'RSS MB':>7} {'lag 1/s':>13} "
           f"{'|col-sho|':>9} {'/scipy':>7}")
    print_head(hdr, stream)
    for r in rows:
        if r.get("error"):
            print(f"{r['structure']:<26} {r['aero']:<13} {fmt(r.get('n_x'), '>3')} {r['method']:<25} "
                  f"ERROR {r['error']}", file=stream)
            continue
        print(f"{r['structure']:<26} {r['aero']:<13} {r['n_x']:>3} {r['method']:<25} "
              f"{fmt(r.get('cold_s'), '8.2f')} {fmt(r.get('cold_cpu_s'), '7.2f')} {fmt(r.get('cold_iter'), '>3')} "
              f"{fmt(r.get('warm_s'), '7.3f')} {fmt(r.get('warm_cpu_s'), '6.3f')} {fmt(r.get('warm_iter'), '>3')} "
              f"{fmt(r.get('step_s'), '7.3f')} {fmt(r.get('step_cpu_s'), '6.3f')} {fmt(r.get('step_iter'), '>3')} "
              f"{fmt(r.get('peak_rss_mb'), '7.0f')} "
              f"{fmt(r.get('lag_damping_per_s'), '13.9f')} {fmt(r.get('col_sho_diff'), '9.1e')} "
              f"{fmt(r.get('scipy_ratio'), '7.1f')}", file=stream)


def write_csv(rows, path) -> None:
    """One CSV line per (model, method) with CSV_FIELDS (extra keys such as 'tree' are dropped)."""
    from casrotor.io import write_csv as write
    write(path, rows, CSV_FIELDS, ignore_extra=True)


def _number(text):
    """A CSV cell as bool, int or float where it is one, else the text."""
    if text in ("True", "False"):
        return text == "True"
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text


def read_rows(path) -> list:
    """Rows of a CSV written by a benchmark or study, numbers as numbers; empty cells are left
    out of the row (``row.get(key)`` is None for them)."""
    from casrotor.io import read_csv
    return [{k: _number(v) for k, v in r.items() if v != ""} for r in read_csv(path)]

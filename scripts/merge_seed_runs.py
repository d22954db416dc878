"""Join the seed_figures.csv of several ``casrotor figures`` runs (each with some branches) into
one CSV that ``casrotor figures --from-csv`` redraws and judges as a whole.

Rows of the aerodynamic states' modes ("aero-k", "rotor aero-k": the ONERA and dynamic-inflow
states) are left out: no figure or statement reads them, and they are most of a dynamic-stall
branch's rows. A branch (analysis, theory, theta0) found in two inputs is an error unless
``--replace`` is given, in which case the later input's rows of that branch win.

    python scripts/merge_seed_runs.py --out merged.csv base.csv run1/seed_figures.csv run2/seed_figures.csv
"""

from __future__ import annotations

import argparse
import sys

from casrotor.errors import InputError
from casrotor.io import write_csv
from casrotor.seed.curves import read_results_csv


def branch_key(row) -> tuple:
    return row["analysis"], row["aero"], float(row["theta0_deg"])


def is_aerodynamic_state(label: str) -> bool:
    return label.startswith("aero-") or label.startswith("rotor aero-")


def merge(paths, replace=False) -> tuple:
    """(columns, rows) of the inputs joined, aerodynamic-state rows dropped; InputError on
    different columns, or on a branch in two inputs without ``replace``."""
    columns, by_branch, origin = None, {}, {}
    for path in paths:
        rows = read_results_csv(path)
        if columns is None:
            columns = list(rows[0])
        elif list(rows[0]) != columns:
            raise InputError(f"{path}: columns differ from {paths[0]}")
        here = {}
        for r in rows:
            if not is_aerodynamic_state(r["label"]):
                here.setdefault(branch_key(r), []).append(r)
        for key, branch_rows in here.items():
            if key in by_branch and not replace:
                raise InputError(f"branch {key[0]}/{key[1]}/theta0={key[2]:g} is in both {origin[key]} and {path} "
                                 "(--replace keeps the later)")
            by_branch[key], origin[key] = branch_rows, path
    return columns, [r for rows in by_branch.values() for r in rows]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("inputs", nargs="+", help="seed_figures.csv files, in order")
    ap.add_argument("--out", required=True, help="the joined CSV")
    ap.add_argument("--replace", action="store_true", help="a branch in several inputs: keep the last")
    args = ap.parse_args(argv)
    try:
        columns, rows = merge(args.inputs, args.replace)
    except InputError as exc:
        print(f"merge_seed_runs: error: {exc}", file=sys.stderr)
        return 2
    write_csv(args.out, rows, columns)
    print(f"{args.out}: {len(rows)} rows, {len({branch_key(r) for r in rows})} branches")
    return 0


if __name__ == "__main__":
    sys.exit(main())

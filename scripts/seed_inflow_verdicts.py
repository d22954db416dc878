"""How the seed statements' verdicts move with dynamic inflow: reads the statements of a
``casrotor figures --inflow dynamic`` folder, judged on the isolated blade (statements.csv) and
on each rotor lag mode (statements_rotor_<mode>.csv), and prints a markdown table of the
statements that were computed (verdict other than "not computed" / "needs test data") with the
four verdicts and their evidence.

    .venv/bin/python scripts/seed_inflow_verdicts.py out/seed_di
"""

from __future__ import annotations

import csv
import os
import sys

MODES = ("lag-1 regressing", "lag-1 collective", "lag-1 progressing")
SKIP = ("not computed", "needs test data", "mechanism, not checked")


def _read(path):
    with open(path, newline="") as fh:
        return {(r["figure"], r["statement"]): r for r in csv.DictReader(fh)}


def main(argv=None):
    folder = (argv if argv is not None else sys.argv[1:])[0]
    blade = _read(os.path.join(folder, "statements.csv"))
    rotor = {m: _read(os.path.join(folder, f"statements_rotor_{m.replace(' ', '_')}.csv")) for m in MODES}
    print("| Fig. | statement | blade, uniform | rotor DI regressing | collective | progressing |")
    print("|---|---|---|---|---|---|")
    for key, row in blade.items():
        if row["verdict"] in SKIP:
            continue
        cells = [f"**{row['verdict']}** ({row['evidence']})"]
        for m in MODES:
            r = rotor[m].get(key)
            cells.append("-" if r is None else f"**{r['verdict']}** ({r['evidence']})")
        print(f"| {key[0]} | {key[1]} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()

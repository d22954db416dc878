"""The seed's Figs. 9 and 10 branches (flap-lag-torsion G = 1, G = 0, modified) recomputed on a
grid and mesh of one's choice, for the dynamic-stall rerun of issue 13 item 6 (ONERA with the
identified or literature coefficients, Beddoes-Leishman as a fourth theory).

``casrotor figures`` fixes the mu grid (0.05 steps, or --quick's 0.1 steps on a 16 x 3 mesh that
is too coarse for the identified set, docs/correlation.md); this script takes the grid, the
collectives and the branches as options and runs serially (one process, so that it can share a
loaded machine), writing the same outputs as ``casrotor figures`` (CSV, branch files for
--resume, figures, statements, manifest):

    python scripts/seed_stall_rerun.py --rotor ROTOR.toml --out DIR \\
        --branches flt-G1:beddoes-leishman,flt-G1:dynamic-stall --mus 0,0.1,0.2,0.3,0.4,0.5 \\
        --intervals 40 --collectives 0,3

Several runs into different folders can be joined and judged together with
``--merge DIR1,DIR2,.. --out DIR`` (rows of the later folders replace rows of the same branch in
earlier ones), which replots and judges the joined CSV without solving.
"""

from __future__ import annotations

import argparse
import csv
import os
import sys


def _floats(text):
    return tuple(float(x) for x in text.split(",") if x.strip())


def main(argv=None) -> int:
    from casrotor.errors import InputError
    from casrotor.seed.settings import FigureSettings
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--out", required=True)
    p.add_argument("--rotor", default=None, help="rotor TOML (default: the shipped rotor)")
    p.add_argument("--branches", default="", help="analysis:theory pairs, comma-separated")
    p.add_argument("--mus", default="0,0.1,0.2,0.3,0.4,0.5")
    p.add_argument("--collectives", default="0,3", help="theta0 values [deg]")
    p.add_argument("--intervals", type=int, default=None, help="default: the theory's (80 stall)")
    p.add_argument("--mesh-check", action="store_true")
    p.add_argument("--resume", action="store_true")
    p.add_argument("--merge", default="", help="folders whose seed_figures.csv to join and judge")
    p.add_argument("--bl-as-dynamic-stall", action="store_true",
                   help="with --merge: judge the seed statements with Beddoes-Leishman in the place "
                        "of ONERA (its rows relabelled dynamic-stall, ONERA's dropped)")
    a = p.parse_args(argv)
    try:
        if a.merge:
            return _merge(a.merge.split(","), a.out, _floats(a.mus), _floats(a.collectives),
                          a.bl_as_dynamic_stall)
        pairs = tuple(tuple(b.split(":")) for b in a.branches.split(",") if b)
        if not pairs or any(len(b) != 2 for b in pairs):
            raise InputError(f"--branches: expected analysis:theory pairs, got {a.branches!r}")
        theories = tuple(dict.fromkeys(t for _, t in pairs))  # drawn curves (B-L only if listed)
        settings = FigureSettings(mus=_floats(a.mus), collectives_deg=_floats(a.collectives),
                                  branches=pairs, theories=theories, intervals=a.intervals, mesh_check=a.mesh_check,
                                  rotor=a.rotor, name="stall-rerun", verbose=True)
        from casrotor.seed.run import run_figures
        from casrotor.sweep.executors import make_executor
        m = run_figures(a.out, settings, executor=make_executor("serial"), resume=a.resume,
                        formats=("png",))
        return 0 if m["unconverged_points"] == 0 else 3
    except InputError as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2


def _merge(folders, out, mus, collectives, bl_as_ds=False) -> int:
    """Join the CSVs of ``folders`` (a later folder's branch replaces an earlier one's) and
    replot/judge them into ``out``. ``bl_as_ds``: the statements (which judge the seed's three
    theories) see Beddoes-Leishman as the dynamic-stall theory."""
    from casrotor.seed.run import replot
    from casrotor.seed.settings import ALL_THEORIES, FigureSettings
    rows, header = {}, None
    for f in folders:
        with open(os.path.join(f, "seed_figures.csv"), newline="") as fh:
            r = csv.DictReader(fh)
            header = r.fieldnames
            got = {}
            for row in r:
                key = (row["analysis"], row["aero"], row["theta0_deg"])
                got.setdefault(key, []).append(row)
            rows.update(got)
    if bl_as_ds:
        rows = {k: v for k, v in rows.items() if k[1] != "dynamic-stall"}
        for k in [k for k in rows if k[1] == "beddoes-leishman"]:
            rows[(k[0], "dynamic-stall", k[2])] = [dict(r, aero="dynamic-stall") for r in rows.pop(k)]
    os.makedirs(out, exist_ok=True)
    joined = os.path.join(out, "joined.csv")
    with open(joined, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=header)
        w.writeheader()
        for key in sorted(rows):
            w.writerows(rows[key])
    _lag_table(rows, os.path.join(out, "lag_table.md"))
    replot(joined, out, FigureSettings(mus=mus, collectives_deg=collectives, theories=ALL_THEORIES,
                                                name="stall-rerun"))
    return 0


def _lag_table(rows, path):
    """Markdown table of the lag-1 damping [1/s] per branch and mu ("gap": unconverged or no
    lag-1; "(t)": tracking flags that concern lag-1, as the figures' open circles)."""
    from casrotor.floquet.tracking import flags_for
    mus = sorted({float(r["mu"]) for rs in rows.values() for r in rs})
    lines = ["| analysis | theory | theta0 | " + " | ".join(f"mu {m:g}" for m in mus) + " |",
             "|---|---|---|" + "---|" * len(mus)]
    for (analysis, aero, theta0), rs in sorted(rows.items()):
        cells = []
        for m in mus:
            lag = [r for r in rs if float(r["mu"]) == m and r["label"] == "lag-1"
                   and r["converged"] == "True" and r["damping_per_s"]]
            if not lag:
                cells.append("gap")
                continue
            flag = " (t)" if flags_for(lag[0]["tracking"], "lag-1") else ""
            cells.append(f"{float(lag[0]['damping_per_s']):+.4f}{flag}")
        lines.append(f"| {analysis} | {aero} | {float(theta0):g} | " + " | ".join(cells) + " |")
    with open(path, "w") as fh:
        fh.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    sys.exit(main())

"""Markdown tables of docs/assumptions.md from an assumption study's output folder
(scripts/assumption_study.py): the range table, the robustness table of every statement, the
one-at-a-time stall metrics (hypothesis 1) and the flip thresholds.

    python scripts/assumption_report.py assumption_study [assumption_h2/h2.json] > /tmp/tables.md
    python scripts/assumption_report.py --elastic assumption_elastic > /tmp/elastic.md
    python scripts/assumption_report.py --update-correlation [docs/correlation.md]
    python scripts/assumption_report.py --combined      # the robustness table of every statement

--update-correlation rewrites the column "over the rotor's unknowns" of the statement table in
docs/correlation.md from the robustness CSVs shipped in docs/figures (a link to
docs/assumptions.md on every row).

--elastic (an output folder of ``assumption_study.py --elastic``): the robustness table, the
stall metrics of the rigid blade and flt-G1, the verdict changes per variant and the wall time
per branch.
"""

from __future__ import annotations

import re
import sys

from casrotor.design.assumptions import ranges_markdown
from casrotor.design.verdict_robustness import RIGID_HALVES
from casrotor.io import read_csv, write_text
from casrotor.rotor import load_rotor
from casrotor.seed.statements import SEED_STATEMENTS


def _texts():
    t = {str(i): (fig, text) for i, (fig, text, _c) in enumerate(SEED_STATEMENTS)}
    t |= {lab: (fig, text) for lab, fig, text, _c in RIGID_HALVES}
    return t


def robustness_table(out, judged_only=False):
    """The robustness table; judged_only: without the rows no rotor of the study computed (the
    table of docs/assumptions.md)."""
    import os
    texts = _texts()
    gap_path = f"{out}/robustness_gap.csv"
    gap = {r["statement"]: r for r in read_csv(gap_path)} if os.path.isfile(gap_path) else None
    extra = " nominal with the gap points |" if gap else ""
    lines = ["| # | Fig. | seed statement | verdict (nominal) | over the sampled rotors | verdict counts | "
             "one-at-a-time ends that flip it |" + extra, "|---|---|---|---|---|---|---|" + ("---|" if gap else "")]
    for r in read_csv(f"{out}/robustness.csv"):
        if judged_only and (r["robustness"].startswith("not computed") or r["robustness"] in
                            ("needs test data", "mechanism, not checked")):
            continue
        fig, text = texts[r["statement"]]
        cell = f" {gap[r['statement']]['nominal']} |" if gap else ""
        lines.append(f"| {r['statement']} | {fig} | {text} | {r['nominal']} | **{r['robustness']}** | "
                     f"{r['counts']} | {r['flips']} |" + cell)
    return "\n".join(lines) + "\n"


def metrics_table(out, cols=("onset_mu_0", "trough_mu_0", "trough_per_s_0", "onset_mu_3", "trough_mu_3",
                              "trough_per_s_3", "s0", "s11", "s10R", "s21R")):
    lines = ["| variant | " + " | ".join(cols) + " |", "|---" * (len(cols) + 1) + "|"]
    for r in read_csv(f"{out}/variants.csv"):
        cells = []
        for c in cols:
            v = r.get(c, "")
            try:
                cells.append(f"{float(v):.3g}")
            except ValueError:
                cells.append(v)
        lines.append(f"| {r['variant']} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


def flips_table(out):
    import os
    rows = read_csv(f"{out}/flips.csv") if os.path.isfile(f"{out}/flips.csv") else []
    if not rows:
        return "(no continuous one-at-a-time flip to bisect)\n"
    lines = ["| statement | unknown | last value with the nominal verdict | first value with the other | evaluations |",
             "|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['statement']} | {r['unknown']} | {float(r['nominal_side']):.4g} ({r['verdict_nominal_side']}) | "
                     f"{float(r['flipped_side']):.4g} ({r['verdict_flipped_side']}) | {r['evaluations']} |")
    return "\n".join(lines) + "\n"


def tally(out):
    """Statement ids per robustness word (the 53 catalogue statements only, halves apart)."""
    groups = {}
    for r in read_csv(f"{out}/robustness.csv"):
        word = r["robustness"].replace(" (where computed)", "")
        groups.setdefault(word, []).append(r["statement"])
    return "\n".join(f"- {w}: {', '.join(ids)} ({sum(i.isdigit() for i in ids)} of the 53)"
                     for w, ids in sorted(groups.items())) + "\n"


def changes_table(out, name="variants.csv"):
    """Per variant: the statements whose verdict (agrees/differs) is not the nominal rotor's, and
    how many statements were judged on it (``name``: variants.csv, the coarse grid, or
    variants_gap.csv, with the gap points)."""
    rows = read_csv(f"{out}/{name}")
    nominal = next(r for r in rows if r["variant"] == "nominal")
    sids = [k for k in nominal if k.startswith("s") and k[1:2].isdigit()]
    lines = ["| variant | statements judged (agrees/differs on both) | verdict changed from nominal |", "|---|---|---|"]
    for r in rows:
        judged = [k for k in sids if r[k] in ("agrees", "differs") and nominal[k] in ("agrees", "differs")]
        changed = [f"{k[1:]} ({nominal[k]} -> {r[k]})" for k in judged if r[k] != nominal[k]]
        lines.append(f"| {r['variant']} | {len(judged)} | {'; '.join(changed) or 'none'} |")
    return "\n".join(lines) + "\n"


def walls_table(out):
    import json
    walls = json.load(open(f"{out}/summary.json")).get("branch_wall_time_s", {})
    lines = ["| branch (analysis, theory, theta0) | solved | mean [s] | min [s] | max [s] |", "|---|---|---|---|---|"]
    for k, w in walls.items():
        lines.append(f"| {k} | {w['n']} | {w['mean']:.0f} | {w['min']:.0f} | {w['max']:.0f} |")
    return "\n".join(lines) + "\n"


def h2_table(path):
    """Hypothesis 2 (scripts/assumption_h2.py output): per variant the lag damping [1/s] of G = 0,
    G = 1 and the modified model at each mu, and whether the modified model is between them
    (inside, or within CLOSE/3 of the nearer, the criterion of CurveQuery.between)."""
    import json
    from casrotor.seed.statements.query import CLOSE
    res = json.load(open(path))
    variants = [("nominal (r_f = 0.06 R, k_m = 0.25 c)", "flt-G0", "flt-G1", "modified r_f=0.06 (nominal)")]
    variants += [(f"r_f = {k.split('=')[1]} R", "flt-G0", "flt-G1", k) for k in res
                 if k.startswith("modified r_f=") and "nominal" not in k]
    variants += [(f"k_m = {k.split('=')[1]}", f"flt-G0 k_m={k.split('=')[1]}", f"flt-G1 k_m={k.split('=')[1]}", k)
                 for k in res if k.startswith("modified k_m=")]
    lines = ["| variant | mu | G = 0 | G = 1 | modified | modified between? |", "|---|---|---|---|---|---|"]
    for name, g0, g1, mod in variants:
        if not all(k in res for k in (g0, g1, mod)):
            lines.append(f"| {name} | not computed | | | | |")
            continue
        inside = 0
        for i, mu in enumerate(res[mod]["mu"]):
            a, b, m = res[g0]["damping_per_s"][i], res[g1]["damping_per_s"][i], res[mod]["damping_per_s"][i]
            if None in (a, b, m):
                lines.append(f"| {name} | {mu:g} | {a} | {b} | {m} | not converged |")
                continue
            ok = (m - a) * (m - b) <= 0 or min(abs(m - a), abs(m - b)) <= CLOSE / 3
            inside += ok
            lines.append(f"| {name} | {mu:g} | {a:+.3f} | {b:+.3f} | {m:+.3f} | {'yes' if ok else 'no'} |")
        lines.append(f"| {name} | share | | | | {inside}/{len(res[mod]['mu'])} |")
    return "\n".join(lines) + "\n"


# The column of docs/correlation.md's statement table that links each row to its robustness
# verdict in docs/assumptions.md; the shipped CSVs it is built from (docs/figures).
ROBUSTNESS_HEADER = "over the rotor's unknowns"
ROBUSTNESS_ANCHOR = "assumptions.md#the-robustness-table-every-statement"
SHIPPED = {"rigid": "docs/figures/assumptions_robustness.csv",
           "elastic": "docs/figures/assumptions_elastic_robustness.csv",
           "gap": "docs/figures/assumptions_elastic_robustness_gap.csv"}


def _short(row):
    """A robustness.csv row as a short cell: the verdict word and, for "depends", the ends that
    flip it; the number of rotors it was judged on."""
    word, judged = row["robustness"], _judged_rotors(row)
    if word.startswith("depends on"):
        return f"depends: {row['flips'].replace('; ', ', ')} ({judged} rotors)"
    if word.startswith(("agrees for all", "differs for all")):
        return f"{word.split(' for all')[0]} for all {judged} rotors"
    if word.startswith("not judgeable"):
        return "not judgeable for any rotor (lag mode ambiguous in the window)"
    return word


def robustness_cells(rigid_csv, elastic_csv, gap_csv=None):
    """{statement id: cell} of the correlation column. First the elastic study's verdict with the
    gap points (robustness_gap.csv, the windows as the 0.05 grid has them, over the rotors whose
    gap stages ran), then its coarse-grid verdict where that is the only one or covers more
    rotors (the joint sample has no gap points) or says otherwise, then the rigid study's (19
    rotors, the rigid blade's own unknowns) where it judged the statement."""
    import os
    rigid = {r["statement"]: r for r in read_csv(rigid_csv)}
    elastic = {r["statement"]: r for r in read_csv(elastic_csv)}
    gap = {r["statement"]: r for r in read_csv(gap_csv)} if gap_csv and os.path.isfile(gap_csv) else {}
    judged = lambda r: r is not None and r["robustness"].startswith(("agrees", "differs", "depends", "not judgeable"))  # noqa: E731
    cells = {}
    for sid in elastic:
        e, g, r = elastic[sid], gap.get(sid), rigid.get(sid)
        parts = []
        if judged(g):
            parts.append(f"{_short(g)}, gap grid")
        if judged(e) and (not parts or _judged_rotors(e) > _judged_rotors(g) or _short(e) != _short(g)):
            parts.append(f"{_short(e)}, coarse grid")
        if judged(r) and not r["robustness"].startswith("not judgeable"):
            parts.append(f"rigid study: {_short(r)}")
        cells[sid] = f"{'; '.join(parts) or _short(g or e)} ([why]({ROBUSTNESS_ANCHOR}))"
    return cells


def _judged_rotors(row):
    return sum(int(c.split(": ")[1]) for c in row["counts"].split("; ")
               if c and c.split(": ")[0] in ("agrees", "differs"))


def _cells(line):
    """The cells of one markdown table row (escaped pipes "\\|" stay inside their cell)."""
    return [c.strip() for c in re.split(r"(?<!\\)\|", line.strip())[1:-1]]


STATEMENT_TABLE_HEAD = "| # | Fig. | seed statement | casrotor |"


def statement_table(text):
    """(lines, index of the header line, header cells, [row cells]) of the statement table of
    docs/correlation.md in ``text``."""
    lines = text.split("\n")
    start = next(i for i, ln in enumerate(lines) if ln.startswith(STATEMENT_TABLE_HEAD))
    rows = []
    for ln in lines[start + 2:]:
        if not ln.startswith("| "):
            break
        rows.append(_cells(ln))
    return lines, start, _cells(lines[start]), rows


def update_correlation(path, cells):
    """Rewrite the ROBUSTNESS_HEADER column of the statement table in ``path`` (added as the last
    column if absent) from ``cells`` ({statement id: text}); returns the new text."""
    lines, start, head, rows = statement_table(open(path).read())
    if ROBUSTNESS_HEADER not in head:
        head.append(ROBUSTNESS_HEADER)
        lines[start] = "| " + " | ".join(head) + " |"
        lines[start + 1] = "|" + "---|" * len(head)
    col = head.index(ROBUSTNESS_HEADER)
    for i, row in enumerate(rows, start + 2):
        row += [""] * (len(head) - len(row))
        row[col] = cells.get(row[0], "")
        lines[i] = "| " + " | ".join(row) + " |"
    return "\n".join(lines)


def combined_table(correlation_path, rigid_csv, elastic_csv, gap_csv=None, flips_csv=None):
    """The robustness table of every statement (docs/assumptions.md, "The robustness table"):
    the full run's verdict (docs/correlation.md), the nominal verdict on the study's grid, the
    correlation column's robustness cell (robustness_cells) and the bisected brackets of
    flips.csv (with its grid column, when it has one)."""
    import os
    texts = _texts()
    full = {c[0]: c[3].strip("*") for c in statement_table(open(correlation_path).read())[3]}
    thresholds = {}
    if flips_csv and os.path.isfile(flips_csv):
        for r in read_csv(flips_csv):
            if not r["verdict_flipped_side"]:  # no midpoint flipped: the flip lies between the last one and the end
                other = {"agrees": "differs", "differs": "agrees"}.get(r["verdict_nominal_side"], "?")
                r = dict(r, verdict_flipped_side=f"{other}: the range end, no midpoint flipped")
            thresholds.setdefault(r["statement"], []).append(
                f"{r['unknown']} between {float(r['nominal_side']):.4g} ({r['verdict_nominal_side']}) and "
                f"{float(r['flipped_side']):.4g} ({r['verdict_flipped_side']})"
                + (f", {r['grid']} grid" if r.get("grid") else ""))
    cells = robustness_cells(rigid_csv, elastic_csv, gap_csv)
    study_grid = {r["statement"]: r["nominal"] for r in read_csv(elastic_csv)}
    if gap_csv and os.path.isfile(gap_csv):
        study_grid |= {r["statement"]: r["nominal"] for r in read_csv(gap_csv)}
    out = ["| # | Fig. | seed statement | full run (nominal, 0.05 grid) | nominal, study grid | over the rotor's "
           "unknowns | bisected threshold |", "|---|---|---|---|---|---|---|"]
    for sid, cell in cells.items():
        fig, text = texts[sid]
        cell = cell.replace(f" ([why]({ROBUSTNESS_ANCHOR}))", "")
        out.append(f"| {sid} | {fig} | {text} | {full.get(sid, '(half of ' + sid[:-1] + ')')} | {study_grid[sid]} | "
                   f"**{cell}** | {'; '.join(thresholds.get(sid, []))} |")
    return "\n".join(out) + "\n"


def main(argv=None):
    args = sys.argv[1:] if argv is None else argv
    if args and args[0] == "--combined":  # the robustness table of every statement, shipped CSVs
        print(combined_table("docs/correlation.md", SHIPPED["rigid"], SHIPPED["elastic"], SHIPPED["gap"],
                             "docs/figures/assumptions_elastic_flips.csv"))
        return 0
    if args and args[0] == "--update-correlation":  # docs/correlation.md from the shipped CSVs
        path = args[1] if len(args) > 1 else "docs/correlation.md"
        text = update_correlation(path, robustness_cells(SHIPPED["rigid"], SHIPPED["elastic"], SHIPPED["gap"]))
        write_text(path, text)  # whole or not at all
        return 0
    if args and args[0] == "--elastic":
        out = args[1]
        print("## Robustness (elastic study)\n\n" + robustness_table(out))
        print("## Robustness, judged rows only\n\n" + robustness_table(out, judged_only=True))
        print("## Tally\n\n" + tally(out))
        cols = ("onset_mu_0", "trough_mu_0", "onset_mu_3", "trough_mu_3", "flt-G1_onset_mu_0", "flt-G1_trough_mu_0",
                "flt-G1_trough_per_s_0", "flt-G1_onset_mu_3", "flt-G1_trough_mu_3")
        print("## Stall metrics per variant\n\n" + metrics_table(out, cols))
        print("## Verdict changes\n\n" + changes_table(out))
        import os
        if os.path.isfile(f"{out}/variants_gap.csv"):
            print("## Verdict changes with the gap points\n\n" + changes_table(out, "variants_gap.csv"))
        print("## Flips\n\n" + flips_table(out))
        print("## Wall time per branch\n\n" + walls_table(out))
        return 0
    out = args[0] if args else "assumption_study"
    print("## Ranges\n\n" + ranges_markdown(load_rotor()))
    print("## Robustness\n\n" + robustness_table(out))
    print("## Stall metrics per variant\n\n" + metrics_table(out))
    print("## Flips\n\n" + flips_table(out))
    if len(args) > 1:
        print("## Hypothesis 2\n\n" + h2_table(args[1]))
    return 0


if __name__ == "__main__":
    sys.exit(main())

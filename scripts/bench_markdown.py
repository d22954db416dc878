"""Markdown rows of `casrotor bench` CSVs (the tables of docs/performance.md).

    python scripts/bench_markdown.py A.csv [B.csv ...]

One row per (model, method): n_x, CPU seconds of cold / warm / step with their IPOPT iterations,
the compile (or cached-library load) wall seconds of the jit methods, peak RSS and the lag
damping with all the digits the CSV has (the identity check compares them).
"""

import sys

from casrotor.bench.report import fmt, read_rows


def main(paths):
    print("| structure | aero | n_x | method | cold CPU s (it) | warm CPU s (it) | step CPU s (it) | compile s | RSS MB | lag damping 1/s |")
    print("|---|---|--:|---|--:|--:|--:|--:|--:|--:|")
    for path in paths:
        for r in read_rows(path):
            if r.get("error"):
                print(f"| {r['structure']} | {r['aero']} | {fmt(r.get('n_x'), 'd')} | {r['method']} | ERROR {r['error']} |||||")
                continue
            print(f"| {r['structure']} | {r['aero']} | {r['n_x']} | {r['method']} "
                  f"| {fmt(r.get('cold_cpu_s'), '.3f')} ({fmt(r.get('cold_iter'), 'd')}) "
                  f"| {fmt(r.get('warm_cpu_s'), '.3f')} ({fmt(r.get('warm_iter'), 'd')}) "
                  f"| {fmt(r.get('step_cpu_s'), '.3f')} ({fmt(r.get('step_iter'), 'd')}) "
                  f"| {fmt(r.get('compile_s'), '.1f')} | {fmt(r.get('peak_rss_mb'), '.0f')} "
                  f"| {fmt(r.get('lag_damping_per_s'), '.12f')} |")


if __name__ == "__main__":
    main(sys.argv[1:])

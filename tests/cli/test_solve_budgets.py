"""Iteration limits by theory (casrotor.blade.solve_budgets, issue 17 item 5): the defaults
reach every place the --max-iter default is taken (stability/trim/sweep through
casrotor.cli.options, the seed figures through FigureSettings); a stall solve that does not
converge within its limit ends in exit 3 with one line that says what to do; a good point
still converges within the default limit.

Cheap case: the rigid blade with ONERA dynamic stall on an 8 x 2 mesh with 2 x 1 stations
(18 states): the failure is made with the limit (patched to 2: the cold solve needs 7), not by
a hard point, so the test takes seconds; the real default on a real failing point is measured
in docs/notes/interrupts_and_outputs.md ("Time budgets")."""

from __future__ import annotations

import json

import pytest

from casrotor.blade import solve_budgets
from casrotor.cli import options
from casrotor.cli.main import build_parser, main
from casrotor.seed import FigureSettings

CHEAP = ["stability", "--aero", "dynamic-stall", "--mu", "0.3", "--intervals", "8", "--degree", "2",
         "--elements", "2", "--gauss-points", "1", "--tol", "0"]


def parsed(*words):
    return build_parser().parse_args(list(words))


def test_the_theory_default_reaches_the_method():
    assert options.method(parsed("stability", "--aero", "dynamic-stall")).max_iter == solve_budgets.STALL_MAX_ITER
    assert options.method(parsed("sweep", "--aero", "beddoes-leishman")).max_iter == solve_budgets.STALL_MAX_ITER
    assert options.method(parsed("trim", "--aero", "linear")).max_iter == 200
    assert options.method(parsed("stability", "--method", "shooting", "--aero", "dynamic-stall")).max_iter == 40
    assert options.method(parsed("stability", "--aero", "dynamic-stall", "--max-iter", "7")).max_iter == 7
    specs = {s.aero: s.max_iter for s in FigureSettings.full().branch_specs()}
    assert specs["dynamic-stall"] == solve_budgets.STALL_MAX_ITER and specs["linear"] == 200
    assert FigureSettings.full(max_iter=123).branch_specs()[0].max_iter == 123


def test_the_help_shows_the_defaults(capsys):
    with pytest.raises(SystemExit):
        main(["stability", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert f"{solve_budgets.STALL_MAX_ITER} IPOPT iterations for the dynamic-stall theories" in text


def test_a_stall_solve_past_its_limit_ends_in_one_line_with_what_to_do(monkeypatch, capsys):
    monkeypatch.setitem(solve_budgets.DEFAULT_MAX_ITER, "dynamic-stall", 2)
    assert main(CHEAP) == 3
    lines = [line for line in capsys.readouterr().err.splitlines() if line.strip()]
    assert len(lines) == 1, lines
    assert "after 2 iterations" in lines[0] and "iteration limit 2 (dynamic-stall, --max-iter)" in lines[0]
    assert "continuation" in lines[0] and "robust_point" in lines[0] and "raise --max-iter" in lines[0]


def test_a_good_stall_point_converges_within_the_default_limit(capsys):
    assert main(CHEAP + ["--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert 0 < out["iterations"] <= solve_budgets.STALL_MAX_ITER

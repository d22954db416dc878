"""Iteration limits of the periodic solve by aerodynamic theory: the default of ``--max-iter``
for every command (stability, trim, sweep, sensitivity, boundary) and of the seed figures, and
the hint a failed solve prints.

Why a limit per theory (issue 17, item 5: a failing dynamic-stall point must say so in under
30 s at the default settings). A failing collocation solve runs to its iteration limit; with
the dynamic-stall theories at the default mesh (N = 80, d = 4, 5 x 2 stations, about 0.5 s of
an idle core per IPOPT iteration) the former limit of 200 took 94-118 s to say so. What good
solves need, measured with ``scripts/solve_budget_probe.py`` (rigid-flap-lag and flap-lag,
ONERA dynamic stall, cold starts from the zero state over the seed's grid, alpha_s = 16 deg;
docs/notes/interrupts_and_outputs.md, "Time budgets", has the table):

- cold solves at mu 0..0.55, theta0 0..6 deg: MEASURED_COLD_MAX iterations at most;
- warm steps of a continuation (sweep, figures, the robust ladder's rungs): 3-4 iterations;
- cold starts at deep stall, outside the seed's grid, 34 (mu 0.35, 8 deg) to 183 (mu 0.4,
  10 deg) at N = 40 (docs/method_study.md): reached by continuation, not cold.

STALL_MAX_ITER = 40 is a margin of 40 / MEASURED_COLD_MAX over the worst good cold solve of the
seed's grid (and 10 over a warm step); a deep-stall cold start beyond it is reported as not
converged, with the hint below, in about a fifth of the former time. Linear and quasisteady
aerodynamics keep 200: their cold solves converge in 4-8 iterations at the hardest points of
the tests (docs/validation.md, "Reliability"), an iteration costs a tenth or less of a
dynamic-stall one (no aerodynamic states), and no slow failure of theirs was reported that an
iteration limit, rather than the CPU budget of casrotor.periodic.ipopt, would bound.

Shooting keeps its own default (casrotor.periodic.shooting.Shooting.max_iter, 40 Newton steps;
6-18 are needed at the points of docs/method_study.md).
"""

from __future__ import annotations

# The worst good cold solve measured over the seed's grid (see the module docstring).
MEASURED_COLD_MAX = 8
# IPOPT iteration limit of the dynamic-stall theories (ONERA and Beddoes-Leishman, the theories
# with aerodynamic states); Beddoes-Leishman is taken with ONERA: the same splines, the same
# mesh and fewer states per station (4 against 7), not measured separately.
STALL_MAX_ITER = 40
# The former limit of every theory, kept where no failure is slow (module docstring).
DEFAULT_MAX_ITER = {"linear": 200, "quasisteady": 200,
                    "dynamic-stall": STALL_MAX_ITER, "beddoes-leishman": STALL_MAX_ITER}
# What the robust ladder's last collocation rung may use (casrotor.sweep.robust): the former
# limit, which the 183-iteration deep-stall cold start of docs/method_study.md fits.
ESCALATED_MAX_ITER = 200
SHOOTING_MAX_ITER = 40   # = Shooting().max_iter; repeated here so the command line names it


def default_max_iter(aero: str, method: str = "collocation") -> int:
    """The iteration limit of ``method`` (collocation: IPOPT iterations, DEFAULT_MAX_ITER by
    theory ``aero``, 200 for a theory not listed; shooting: Newton steps, SHOOTING_MAX_ITER)."""
    if method == "shooting":
        return SHOOTING_MAX_ITER
    return DEFAULT_MAX_ITER.get(aero, 200)


def describe_defaults() -> str:
    """The defaults as the ``--max-iter`` help text says them."""
    return (f"{STALL_MAX_ITER} IPOPT iterations for the dynamic-stall theories, "
            f"{DEFAULT_MAX_ITER['linear']} for linear and quasisteady; {SHOOTING_MAX_ITER} Newton steps for shooting")


def failure_hint(aero: str, max_iter: int) -> str:
    """What to do when a solve with ``max_iter`` iterations did not converge (one clause, for
    the end of the one-line error)."""
    return (f"iteration limit {max_iter} ({aero}, --max-iter); reach a hard point (deep stall, high mu) "
            f"by continuation (casrotor sweep over mu, or the robust ladder casrotor.sweep.robust.robust_point) "
            f"or raise --max-iter")

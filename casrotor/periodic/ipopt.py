"""IPOPT on a system of equations g(w, p) = 0 (zero objective) with a supplied sparse Jacobian:
the solver behind casrotor.periodic.collocation, with its options and why each is set.
"""

from __future__ import annotations

import casadi as ca

# CPU-time budget of one IPOPT solve [s] (IPOPT max_cpu_time): a bound on solves that will not
# converge, which otherwise run out the 200 iterations (94-118 s for a dynamic-stall point at
# the default mesh, N = 80, on an idle machine; 1070 s wall for the flap-lag-torsion direct
# solve of the robust ladder at load ~18). CPU time, not wall time: on a shared machine a
# wall-clock limit would cut good solves whenever other jobs run (wall 5-12x CPU at load 18-24
# on 2 cores). The value is set by what good solves need, measured at load ~24
# (docs/notes/interrupts_and_outputs.md, "Time budgets"): the cold rigid dynamic-stall solve
# at mu = 0.3, theta0 = 3 deg, alpha_s = 16 deg converges in 7 iterations, and its first 5
# alone took 23 s of CPU there (the contention inflates CPU time several-fold): a 20 s budget
# cut it. 120 s leaves a margin of about 4 over that solve. It does not bring a failing
# dynamic-stall point near 30 s; the stall theories' iteration limit of 15 does what can be done
# there (casrotor.blade.solve_budgets, measured). Cold starts at deep stall that
# need 100+ iterations (183 at mu = 0.4, theta0 = 10 deg, docs/method_study.md) can exceed it
# under load; continuation (sweep, casrotor.sweep.robust) converges them in a few iterations
# per step. Override per method: Collocation(ipopt={"ipopt.max_cpu_time": seconds}).
CPU_BUDGET_S = 120.0


def equation_solver(w: ca.MX, p: ca.MX, g: ca.MX, jac_g: ca.Function, *, tol: float, max_iter: int,
                    options: dict | None = None) -> ca.Function:
    """nlpsol solving g(w, p) = 0 (zero objective) to ``tol`` in at most ``max_iter`` iterations,
    with the constraint Jacobian ``jac_g`` (w, p) -> (g, dg/dw) handed to IPOPT (CasADi would
    otherwise colour the whole Jacobian); ``options`` override the defaults below."""
    nlp = {"x": w, "p": p, "f": 0, "g": g}
    opts = {"ipopt.tol": tol, "ipopt.constr_viol_tol": tol, "ipopt.max_iter": max_iter,
            "ipopt.max_cpu_time": CPU_BUDGET_S,
            "ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes",
            # no gradient-based scaling: it costs a Jacobian evaluation per solve (one in
            # five of a warm step: largest model 1.30 -> 1.07 s CPU); the tests' cold starts
            # (all models, hover to mu = 0.55) converge as before without it
            "ipopt.nlp_scaling_method": "none",
            # METIS fill-reducing ordering: MUMPS's automatic choice picked a poor one for
            # the elastic blade with 3 and 4 modes per motion (step 15.2 -> 3.5 s CPU with
            # METIS) and METIS is as fast elsewhere (docs/performance_scaling.md)
            "ipopt.mumps_pivot_order": 5,
            "jac_g": jac_g, "calc_lam_p": False, "calc_lam_x": False, "no_nlp_grad": True}
    if w.numel() == g.numel():
        # A square system (no objective, as many equations as unknowns): with a nonsingular
        # Jacobian the step solves J dw = -g whatever the Hessian block of the KKT matrix
        # is, so give IPOPT an exact, structurally empty Hessian. A limited-memory one
        # costs extra back-solves per iteration in IPOPT's low-rank augmented solver
        # (rigid blade step with jit: 17.4 -> 11.9 ms CPU; no measurable change on the
        # largest model, where the factorisation dominates; docs/performance.md).
        lam_g = ca.MX.sym("lam_g", g.numel())
        zero = ca.Function("zero_hessian", [w, p, ca.MX.sym("lam_f"), lam_g],
                           [ca.MX(w.numel(), w.numel())],
                           ["x", "p", "lam_f", "lam_g"], ["hess_gamma_x_x"])
        opts |= {"ipopt.hessian_approximation": "exact", "hess_lag": zero}
    else:
        opts["ipopt.hessian_approximation"] = "limited-memory"
    opts.update(options or {})
    return ca.nlpsol("periodic_collocation", "ipopt", nlp, opts)

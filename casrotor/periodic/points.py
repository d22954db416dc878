"""Functions of one collocation point: the stacked right-hand side and integrands fh = [f; h]
(x, t, z, p) and their derivatives, each formed once per problem after common-subexpression
elimination (the blade models repeat subexpressions inside f and between f and h;
flap-lag-torsion: 47k -> 20k instructions for fh) and kept in casrotor.periodic.cache.SOLVERS
with the problem's rhs as the weak owner.

These are the per-point blocks from which casrotor.periodic.collocation assembles its equations'
Jacobians; they hold no collocation coefficient.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

from casrotor.periodic.cache import SOLVERS
from casrotor.periodic.problem import PeriodicProblem


def _point_expression(problem: PeriodicProblem):
    """SX symbols (x, t, z, p) and fh = cse([f; h]) at one point (h only if the problem has
    outputs)."""
    x, t = ca.SX.sym("x", problem.n_x), ca.SX.sym("t")
    z, p = ca.SX.sym("z", problem.n_z), ca.SX.sym("p", len(problem.p))
    fh = problem.rhs(x, t, z, p)
    if problem.n_h:
        fh = ca.vertcat(fh, problem.outputs(x, t, z, p))
    return x, t, z, p, ca.cse(fh)


# Largest point-Jacobian graph (SX nodes) that is cse'd a second time after differentiating
# (point_functions). Measured before/after the second cse (peak RSS of the construction, CPU s):
# modified flap-lag-torsion + ONERA 47 / 117 states: 243k -> 222k / 656k -> 560k instructions
# for +2.7 / +6.9 s and +80 / +200 MB; flap-lag-torsion, linear, 4 modes: 806k -> 767k for +9 s
# and +300 MB; the 6- and 7-mode blades (more than 2.6M) reached 1.3 and 2.2 GB.
SECOND_CSE_MAX = 1_000_000


def point_functions(problem: PeriodicProblem, jit: bool = False):
    """``nominal`` (x, t, z, p) -> fh, ``jacobian`` -> (fh, nonzeros of d fh / d(x, z)) and the
    sparsity of that block. ``jit``: both compiled to C (casrotor.periodic.compiled)."""
    def build():
        x, t, z, p, fh = _point_expression(problem)
        # cse again after differentiating: forward AD repeats subexpressions across its
        # directions (largest model: 243k -> 222k instructions, point-Jacobian evaluation
        # ~25 % cheaper, bit-identical values; docs/performance.md, issue 16) -- but only up to
        # SECOND_CSE_MAX instructions: the cse's own time and memory grow faster than the graph
        # (flap-lag-torsion with 4 modes per motion: 806k -> 767k instructions for +9 s and
        # +300 MB of construction; 6 and 7 modes peaked at 1.3 and 2.2 GB)
        jac = ca.jacobian(fh, ca.vertcat(x, z))
        if ca.n_nodes(jac) <= SECOND_CSE_MAX:
            jac = ca.cse(jac)
        names = ["x", "t", "z", "p"]
        nominal = ca.Function("colloc_point", [x, t, z, p], [fh], names, ["fh"])
        jacobian = ca.Function("colloc_point_jac", [x, t, z, p], [fh, jac.nz[:]], names, ["fh", "jac_nz"])
        return nominal, jacobian, jac.sparsity()

    def build_compiled():
        # the compiled pair is generated from the cached SX pair, so the SX pair is built once
        # per problem: the condensed form reads its instruction counts as well, and building it
        # a second time was most of a cold condensed-jit point on the elastic blades (the SX
        # pair stays in memory beside the libraries; docs/performance.md, issue 16)
        from casrotor.periodic.compiled import compile_function
        nominal, jacobian, block = point_functions(problem, False)
        return compile_function(nominal), compile_function(jacobian), block
    return SOLVERS.get(problem.rhs, ("point", problem.outputs, bool(jit)), build_compiled if jit else build)


def parameter_point_function(problem: PeriodicProblem):
    """(x, t, z, p) -> nonzeros of d fh / dp, and the sparsity of that block (the parameter
    derivatives of the equations, for the sensitivities)."""
    def build():
        x, t, z, p, fh = _point_expression(problem)
        jac = ca.jacobian(fh, p)
        return (ca.Function("colloc_point_jac_p", [x, t, z, p], [jac.nz[:]], ["x", "t", "z", "p"], ["jac_nz"]),
                jac.sparsity())
    return SOLVERS.get(problem.rhs, ("point-p", problem.outputs), build)


def rhs_jacobian_derivative(problem: PeriodicProblem) -> ca.Function:
    """(x, t, z, p, dx, dz, dp) -> vec of d/ds J_f(x + s dx, t, z + s dz, p + s dp), J_f = df/dx
    (column-major, dense): the second derivatives the transition-factor derivatives need."""
    def build():
        x, t, z, p, fh = _point_expression(problem)
        dx, dz, dp = ca.SX.sym("dx", problem.n_x), ca.SX.sym("dz", problem.n_z), ca.SX.sym("dp", len(problem.p))
        J = ca.cse(ca.jacobian(fh[:problem.n_x], x))
        dJ = ca.cse(ca.jtimes(ca.vec(J), ca.vertcat(x, z, p), ca.vertcat(dx, dz, dp)))
        return ca.Function("rhs_djac", [x, t, z, p, dx, dz, dp], [ca.densify(dJ)])
    return SOLVERS.get(problem.rhs, ("rhs-djac", problem.outputs), build)


def mapped(function: ca.Function, n: int) -> ca.Function:
    """``function.map(n)``, built once per function and count."""
    return SOLVERS.get(function, ("map", int(n)), lambda: function.map(n))


def evaluate_blocks(function: ca.Function, block: ca.Sparsity, x, t, z, p) -> np.ndarray:
    """A point block function (nonzeros out) at points (columns of x (n_x, n), t (1, n)) with
    common z, p: dense array (n, rows, columns of ``block``)."""
    n = np.shape(x)[1]
    z, p = np.asarray(z, float).reshape(-1, 1), np.asarray(p, float).reshape(-1, 1)
    res = mapped(function, n)(x, t, np.tile(z, (1, n)), np.tile(p, (1, n)))
    return dense_blocks(res[-1] if isinstance(res, tuple) else res, block)


def dense_blocks(nonzeros, block: ca.Sparsity) -> np.ndarray:
    """Block nonzeros (nnz, n), one column per point, as a dense array (n, rows, columns of
    ``block``)."""
    nz = np.asarray(nonzeros)
    out = np.zeros((nz.shape[1], block.size1(), block.size2()))
    brow, bcol = block.get_triplet()
    out[:, brow, bcol] = nz.T
    return out

"""The constraint Jacobian handed to IPOPT, keeping the per-point blocks of its last evaluation.

IPOPT evaluates the constraint Jacobian at every accepted iterate, the converged one included
(its dual-infeasibility test needs it), and the Floquet factors of the solved orbit need the
same per-point blocks d[f; h]/d(x, z) at the same collocation states
(casrotor.periodic.collocation, ``factor_data``). Evaluating them once more after the solve was
one in six point-Jacobian evaluations of a sweep step on the largest model, and one in two of a
warm re-solve (docs/performance.md, issue 16). This Callback wraps the Function (w, p) -> (g,
dg/dw, block nonzeros) and passes (g, dg/dw) to IPOPT, remembering the block nonzeros with the
exact bytes of the collocation states, unknowns z and parameters p they were evaluated at (the
blocks depend on nothing else); ``blocks_at`` returns them only for bit-identical arguments, so
a reused block is the very array a fresh evaluation would give. Only the last evaluation is
kept (one array of n_nz x N d per solver, not one per orbit).
"""

from __future__ import annotations

import casadi as ca
import numpy as np


class CachingJacobian(ca.Callback):
    """(w, p) -> (g, jac_g_x) for IPOPT's ``jac_g`` option, from ``inner`` (w, p) -> (g, J,
    JNZ); the JNZ of the last call are kept (``blocks_at``). ``states`` and ``unknowns``: the
    slices of w holding the collocation states and z (casrotor.periodic.layout)."""

    def __init__(self, inner: ca.Function, states: slice, unknowns: slice):
        ca.Callback.__init__(self)
        self.inner, self.states, self.unknowns = inner, states, unknowns
        self.key, self.nonzeros = None, None
        self.construct("collocation_jac_g_cached", {})

    def get_n_in(self):
        return 2

    def get_n_out(self):
        return 2

    def get_name_in(self, i):
        return ("x", "p")[i]

    def get_name_out(self, i):
        return ("g", "jac_g_x")[i]

    def get_sparsity_in(self, i):
        return self.inner.sparsity_in(i)

    def get_sparsity_out(self, i):
        return self.inner.sparsity_out(i)

    def eval(self, arg):
        g, J, JNZ = self.inner(arg[0], arg[1])
        w = np.asarray(arg[0]).reshape(-1)
        self.key = _key(w[self.states], w[self.unknowns], arg[1])
        self.nonzeros = JNZ
        return [g, J]

    def blocks_at(self, xc, z, p):
        """The block nonzeros (nnz of a block, N d) of the last evaluation if it was at exactly
        these collocation states xc (N d, n_x), unknowns z and parameters p (compared byte for
        byte), else None."""
        if self.key is None or _key(xc, z, p) != self.key:
            return None
        return np.asarray(self.nonzeros)


def _key(xc, z, p) -> tuple:
    return tuple(np.ascontiguousarray(np.asarray(a, float).reshape(-1)).tobytes() for a in (xc, z, p))

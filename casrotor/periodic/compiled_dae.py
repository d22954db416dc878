"""A CVODES right-hand side evaluated by compiled C code (Shooting(jit=True)).

The shooting integrators (casrotor.periodic.shooting) are built from SX expressions, which
CasADi evaluates in its virtual machine; the variational system of the largest model has
n_x (n_x + 2) = 2 303 states. Here the DAE's right-hand sides are generated as C, compiled
once and cached on disk (casrotor.periodic.compiled), and the integrator is built on an MX DAE
that calls the compiled Function: the same expression graph, so the same arithmetic (the
states it integrates are bit-identical to the SX integrator's in the tests).

CasADi's CVODES interface forms derivative Functions of the DAE when it is built, which a
compiled library does not carry; the external is therefore loaded with ``enable_fd`` so that
construction succeeds. Those derivatives are never evaluated as long as CVODES runs Adams with
functional iteration (no Newton matrices; the only mode Shooting allows with jit) and no
sensitivities of the integrator are asked for (shooting integrates its variational equations
as plain states). Finite differences would otherwise enter only through BDF's Newton matrix.
"""

from __future__ import annotations

import casadi as ca

from casrotor.periodic.compiled import compile_function


def compiled_dae(dae: dict, name: str) -> dict:
    """The DAE dict ``dae`` (SX: x, t, p, ode and optionally quad) with ode and quad evaluated by
    a compiled Function ``name`` of (x, p, t); returns an MX DAE dict for ca.integrator."""
    outputs = [k for k in ("ode", "quad") if k in dae]
    fun = ca.Function(name, [dae["x"], dae["p"], dae["t"]], [dae[k] for k in outputs], ["x", "p", "t"], outputs)
    compiled = compile_function(fun, options={"enable_fd": True})
    x, p, t = (ca.MX.sym(k, dae[k].sparsity()) for k in ("x", "p", "t"))
    values = compiled(x, p, t)
    values = values if isinstance(values, (list, tuple)) else [values]
    return {"x": x, "p": p, "t": t} | dict(zip(outputs, values))

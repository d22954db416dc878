"""The Floquet factors of a full-transcription solve reuse the point blocks of IPOPT's last
Jacobian evaluation (casrotor.periodic.jacobian_cache).

The reuse must be invisible: the blocks are taken only when IPOPT's last evaluation was at
exactly the orbit's collocation states, z and p (byte for byte), and then the factors must
equal those of a fresh evaluation of the point Jacobians (Collocation.point_jacobians, the
mapped SX Function, against the same Function mapped inside IPOPT's MX Jacobian: the same
arithmetic, so equal to round-off; 1e-13 relative allows for a different summation order in
the batched solve, which is the same in both paths here). At any other state the cache must
miss.
"""

import numpy as np
import pytest

from casrotor.blade.model import SpanwiseMesh
from casrotor.blade.point import blade_model, periodic_problem
from casrotor.blade.spec import BladeSpec
from casrotor.periodic.collocation import Collocation
from casrotor.rotor import load_rotor
from casrotor.rotor.operating import OperatingPoint

ROTOR = load_rotor()
OP = OperatingPoint.from_degrees(mu=0.3, alpha_s_deg=16.0, theta0_deg=3.0)
OP2 = OperatingPoint.from_degrees(mu=0.31, alpha_s_deg=16.0, theta0_deg=3.0)


@pytest.mark.parametrize("structure, aero", [("rigid-flap-lag", "linear"), ("rigid-flap-lag", "quasisteady")])
def test_factors_from_ipopt_blocks_equal_fresh(structure, aero):
    model = blade_model(ROTOR, BladeSpec(structure, aero, mesh=SpanwiseMesh(5, 1)))
    method = Collocation(intervals=12)
    problem, problem2 = periodic_problem(model, OP), periodic_problem(model, OP2)
    cold = method.solve(problem)
    assert method.solved_point_blocks(problem, cold) is not None
    step = method.solve(problem2, guess=cold)          # a sweep step (3-4 IPOPT iterations)
    blocks = method.solved_point_blocks(problem2, step)
    assert blocks is not None, "IPOPT's last Jacobian was not at the returned iterate"
    xc = step.stats["collocation_states"]
    fresh = method.point_jacobians(problem2, xc, step.z, step.p)
    np.testing.assert_allclose(blocks, fresh, rtol=0, atol=1e-13 * np.max(np.abs(fresh)))
    _, reused = method.transition_factors(problem2, step)
    direct, _, _ = method.factor_data(problem2, xc, step.z, step.p)
    np.testing.assert_allclose(np.array(reused), np.array(direct), rtol=0, atol=1e-13)
    # the cold orbit is no longer the last evaluation, and a perturbed state is not it: misses
    assert method.solved_point_blocks(problem, cold) is None
    built = method.solver(problem2)[2]
    assert built.blocks_at(xc + 1e-12, step.z, step.p) is None
    assert built.blocks_at(xc, step.z, step.p) is not None

"""The bordered block solve of the rotor's transition factors (casrotor.rotorsystem.block_factors)
against the collocation layer's dense solve of the same equations, on the twisted passage of
the rigid blade (linear theory, mu = 0.3 with the seed's 16 deg tilt, 12 intervals per rev)."""

from dataclasses import replace

import numpy as np

from casrotor.blade.point import blade_model, periodic_problem
from casrotor.blade.spec import BladeSpec
from casrotor.periodic.collocation import Collocation
from casrotor.rotor import load_rotor
from casrotor.rotor.operating import OperatingPoint
from casrotor.rotorsystem.block_factors import bordered_factors
from casrotor.rotorsystem.problem import rotor_problem, states_from_blade
from casrotor.rotorsystem.stability import rotor_model, scaled_method
from casrotor.rotorsystem.twisted import TwistedCollocation


def test_bordered_factors_are_the_dense_factors():
    rotor, spec = load_rotor(), BladeSpec("rigid-flap-lag", "linear")
    op = OperatingPoint.from_degrees(mu=0.3, alpha_s_deg=16.0, theta0_deg=3.0, coupling=0.0)
    method = Collocation(intervals=12)
    orbit = method.solve(periodic_problem(blade_model(rotor, spec), op))
    model = rotor_model(rotor, spec, 3, "dynamic", "blade")
    problem = replace(rotor_problem(model, op), period=2 * np.pi / 3)
    tw = TwistedCollocation(scaled_method(method, problem.period), model)
    rorbit = tw.solve(problem, states_from_blade(model, orbit))
    _, dense = tw.base.transition_factors(problem, rorbit)
    block = bordered_factors(tw.base, problem, rorbit, 3, model.n_per_blade, 3)
    # the same linear algebra in another order: round-off of O(1) entries (measured 2e-15)
    assert max(np.abs(a - b).max() for a, b in zip(dense, block)) < 1e-12

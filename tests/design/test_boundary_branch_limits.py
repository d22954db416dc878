"""boundary_branch stays where the models hold: the casrotor.limits ranges of its two
parameters, intersected with the caller's bounds (issue 17). The rigid blade's zero-damping
collective traced over the flap-lag coupling R from R = 0.5 in steps of 0.2 in R reaches
R = 0.7 and 0.9; the next corrected point, R = 1.1, is outside R's range [0, 1] and is not
returned (before, only the caller's bounds ended a branch, and the point that left was kept)."""

import math

import pytest

from casrotor import limits
from casrotor.design.boundary import boundary_branch, inside_ranges
from casrotor.periodic.collocation import Collocation
from casrotor.rotor import load_rotor
from casrotor.rotor.operating import OperatingPoint

# the coarse mesh of tests/design/test_boundary.py: the branch's geometry, not its accuracy
COLL = Collocation(intervals=16, degree=3)
OP = OperatingPoint.from_degrees(mu=0.3, theta0_deg=3.0, alpha_s_deg=16.0, coupling=0.5)
# scaled arclength 1 with R scaled by 0.2: steps of about 0.2 in R (the boundary collective
# changes by ~0.05 deg per 0.2 of R, a small part of the scaled step)
BRANCH = dict(method=COLL, step=1.0, n_points=6, direction=1.0, scales=(math.radians(5.0), 0.2))


@pytest.fixture(scope="module")
def rotor():
    return load_rotor()


def test_branch_ends_at_the_edge_of_the_coupling_range(rotor):
    branch = boundary_branch(rotor, OP, "theta0", "coupling", **BRANCH)
    couplings = [p.other["coupling"] for p in branch]
    assert couplings == pytest.approx([0.5, 0.7, 0.9], abs=0.02)   # 6 steps asked, 2 inside
    assert all(limits.RANGES["coupling"].contains(c) for c in couplings)
    assert all(abs(p.damping_per_s) < 1e-8 for p in branch)


def test_callers_bounds_are_intersected_with_the_ranges(rotor):
    branch = boundary_branch(rotor, OP, "theta0", "coupling", bounds={"coupling": (0.0, 0.8)}, **BRANCH)
    assert [p.other["coupling"] for p in branch] == pytest.approx([0.5, 0.7], abs=0.02)
    # a first boundary point outside the box: no branch at all (it lies near 1.7 deg)
    assert boundary_branch(rotor, OP, "theta0", "coupling", bounds={"theta0": (0.0, math.radians(1.0))},
                           **BRANCH) == []


def test_inside_ranges_converts_radians_to_the_degree_range():
    assert inside_ranges("theta0", math.radians(19.9))
    assert not inside_ranges("theta0", math.radians(20.1))
    assert not inside_ranges("mu", 1.01) and not inside_ranges("mu", -0.01)
    assert inside_ranges("lock_number", 1e6)                       # no range: passes
    assert not inside_ranges("lock_number", 5.0, {"lock_number": (6.0, 7.0)})

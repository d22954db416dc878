"""The spanwise aerodynamic quadrature converges at its stated order (casrotor.blade.model.
SpanwiseMesh: equal elements, Gauss-Legendre points in each).

In hover with refined linear theory the section loads are polynomials in the radius along the
equilibrium (no reverse flow, no stall), so the midpoint rule (the seed's one station per
element) must converge as h^2 and two Gauss points per element must already be exact to the
solver tolerance. The reference is the 10 x 6 quadrature (converged to 1e-14, reference.md
sec. 6). The closed-form hover flap damping (gamma/16 in the hingeless, zero-offset limit) is
not used as the reference: this rotor's hinge offset, root cut-out and inflow change it by
about 1 %, more than the quadrature errors measured here.
"""

import math

import pytest

from casrotor.blade.model import SpanwiseMesh
from casrotor.blade.spec import BladeSpec
from casrotor.blade.stability import stability_point
from casrotor.periodic.collocation import Collocation
from casrotor.rotor import load_rotor
from casrotor.rotor.operating import OperatingPoint

ROTOR = load_rotor()
HOVER = OperatingPoint.from_degrees(mu=0.0, theta0_deg=3.0)
METHOD = Collocation(intervals=16)   # hover is an equilibrium: the time mesh is exact here


def _flap_damping(elements, points):
    res = stability_point(ROTOR, HOVER, BladeSpec(mesh=SpanwiseMesh(elements, points)), method=METHOD)
    return res.floquet.mode("flap-1").damping_per_s


@pytest.fixture(scope="module")
def reference():
    return _flap_damping(10, 6)


def test_midpoint_rule_converges_at_second_order(reference):
    errors = [abs(_flap_damping(n, 1) - reference) for n in (5, 10, 20)]
    rates = [math.log2(errors[i] / errors[i + 1]) for i in range(2)]
    assert errors[0] > 1e-2 * abs(reference)           # the seed's 5 midpoints: about 1.9 % low
    for rate in rates:                                  # h^2, with a 10 % allowance for the
        assert 1.8 < rate < 2.2                         # higher-order terms at 5 elements


def test_two_gauss_points_are_exact_for_the_polynomial_hover_loads(reference):
    assert abs(_flap_damping(5, 2) - reference) < 1e-6 * abs(reference)


def test_default_quadrature_by_theory():
    # casrotor.blade.defaults.DEFAULT_SPANWISE (docs/validation.md, "Spanwise quadrature")
    assert BladeSpec().mesh == SpanwiseMesh(5, 2)
    assert BladeSpec(aero="quasisteady").mesh == SpanwiseMesh(5, 3)
    assert BladeSpec(aero="dynamic-stall").mesh == SpanwiseMesh(5, 3)
    assert BladeSpec(aero="beddoes-leishman").mesh == SpanwiseMesh(5, 3)
    assert SpanwiseMesh() == SpanwiseMesh(5, 1)          # the seed's scheme, by name SEED_SPANWISE

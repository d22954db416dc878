"""Default discretisations for each aerodynamic theory: the periodic orbit's collocation mesh
and the spanwise aerodynamic quadrature.

Collocation intervals N by theory (degree 4 Legendre). The stall theories carry C4
static-curve splines whose knots the angle of attack sweeps through; collocation then converges
at fourth to fifth order, not 2d = 8, and N = 40 leaves lag-damping errors of 1.7e-4 to 7.7e-4
1/s at stalled points, N = 80 1e-5 to 5e-5 (the 1e-4 target met), for about twice the cost.
Linear aerodynamics is smooth: N = 40 is at the 1e-10 floor of the IPOPT tolerance.
Source: docs/method_study.md, docs/validation.md (largest model).
"""

from __future__ import annotations

from casrotor.blade.model import SpanwiseMesh

# Beddoes-Leishman carries the same splines; N = 80 met 1e-4 against shooting at mu = 0.3
# (tests/aero/test_beddoes_leishman.py, slow case: 4.2e-5 1/s).
DEFAULT_INTERVALS = {"linear": 40, "quasisteady": 80, "dynamic-stall": 80, "beddoes-leishman": 80}


def default_intervals(aero: str) -> int:
    """Collocation intervals N for theory ``aero`` (DEFAULT_INTERVALS; 40 for others)."""
    return DEFAULT_INTERVALS.get(aero, 40)


def default_collocation(aero: str, **changes):
    """The default Collocation for theory ``aero``: degree 4 Legendre, N by default_intervals."""
    from casrotor.periodic.collocation import Collocation
    return Collocation(**({"intervals": default_intervals(aero)} | changes))


# Spanwise quadrature by theory: (equal elements, Gauss points each). The seed's scheme, five
# elements with one midpoint station each (SpanwiseMesh() = SEED_SPANWISE), is 1.3e-3 1/s off in
# lag damping with linear aerodynamics at mu = 0.3 and 1.7e-2 to 2.2e-2 with the stall theories
# (docs/validation.md, "Spanwise quadrature"). With linear aerodynamics the hover integrand is a
# polynomial that 2 Gauss points integrate exactly, and 5 x 2 is 3.7e-4 off at mu = 0.3 (the
# reverse-flow kink limits the order). Quasisteady stall has no aerodynamic states, so 5 x 3
# (1.3e-4 at mu = 0.3) costs only integrand evaluations. The dynamic-stall theories add 4 or 7
# states per station, and 5 x 2 does not meet the default 1e-3 tolerance: rigid blade, ONERA,
# mu = 0.3, theta0 = 3 deg, alpha_s = 16 deg, 5 x 2 / 5 x 3 / 5 x 4 / 10 x 2 give -0.38749 /
# -0.39019 / -0.39071 / -0.39017 1/s (docs/validation.md, "Spanwise quadrature"): 5 x 2 is
# 2.7e-3 off, 5 x 3 within 5.2e-4 of every finer mesh; Beddoes-Leishman at the same point:
# 5 x 2 / 5 x 3 / 10 x 2 give -0.40884 / -0.41189 / -0.41153 1/s (3.0e-3 and 3.5e-4). So 5 x 3 (15 stations; the rigid blade
# with ONERA has 109 states instead of 74), whose certificate refinement 5 x 4 stays within the
# 20-station limit (casrotor.blade.certificate.spanwise_refinement).
DEFAULT_SPANWISE = {"linear": (5, 2), "quasisteady": (5, 3), "dynamic-stall": (5, 3),
                    "beddoes-leishman": (5, 3)}
SEED_SPANWISE = SpanwiseMesh(elements=5, points=1)


def describe_spanwise_defaults() -> str:
    """DEFAULT_SPANWISE as help text: 'linear 5 x 2, quasisteady 5 x 3, ...' (elements x Gauss points)."""
    return ", ".join(f"{aero} {e} x {g}" for aero, (e, g) in DEFAULT_SPANWISE.items())


def default_spanwise(aero: str) -> SpanwiseMesh:
    """The default spanwise quadrature for theory ``aero`` (DEFAULT_SPANWISE)."""
    elements, points = DEFAULT_SPANWISE.get(aero, (5, 2))
    return SpanwiseMesh(elements=elements, points=points)

"""What ``casrotor bench`` measures: the model and method lists and the operating point.

The structure and aero names are the registries' (casrotor.structure.registry.STRUCTURES,
casrotor.aero.registry.AERO_THEORIES), so a new model is benchmarked without an edit here.
``--quick``: rigid-flap-lag and flap-lag-torsion, linear only.
"""

from __future__ import annotations

from casrotor.aero.registry import AERO_THEORIES as AEROS
from casrotor.structure.registry import STRUCTURES

METHODS = ("collocation", "collocation-condensed", "collocation-jit", "collocation-condensed-jit", "shooting",
           "shooting-jit", "scipy")
QUICK_STRUCTURES = ("rigid-flap-lag", "flap-lag-torsion")
QUICK_AEROS = ("linear",)
# the benchmark point (docs/performance.md): moderate advance ratio, forward shaft tilt
POINT = {"mu": 0.3, "alpha_s_deg": 16.0, "theta0_deg": 3.0}

__all__ = ["AEROS", "METHODS", "POINT", "QUICK_AEROS", "QUICK_STRUCTURES", "STRUCTURES"]

"""Shooting(jit=True): the integrators' right-hand sides as compiled C (casrotor.periodic.
compiled_dae) give the same orbit, Floquet multipliers and lag damping as CasADi's VM.

The compiled Function is the same expression graph as the SX one, and CVODES takes the same
steps on the same values, so the results are equal to round-off; 1e-13 (states, damping in
1/s) leaves room for a compiler contracting a multiply-add differently, far inside the
issue's 1e-9. The finite-difference derivatives the external carries for CVODES's
construction must never be evaluated: with Adams/functional iteration they are not, which the
equality itself shows (an FD Jacobian in the step would change the numbers at ~1e-8).
"""

import shutil

import numpy as np
import pytest

from casrotor.blade.model import SpanwiseMesh
from casrotor.blade.spec import BladeSpec
from casrotor.blade.stability import stability_point
from casrotor.errors import InputError
from casrotor.periodic.shooting import Shooting
from casrotor.rotor import load_rotor
from casrotor.rotor.operating import OperatingPoint

pytestmark = pytest.mark.skipif(shutil.which("cc") is None and shutil.which("gcc") is None,
                                reason="no C compiler")

ROTOR = load_rotor()
OP = OperatingPoint.from_degrees(mu=0.3, alpha_s_deg=16.0, theta0_deg=3.0)
OP2 = OperatingPoint.from_degrees(mu=0.31, alpha_s_deg=16.0, theta0_deg=3.0)


def test_compiled_shooting_equals_vm(tmp_path, monkeypatch):
    monkeypatch.setenv("CASROTOR_CACHE", str(tmp_path))
    blade = BladeSpec("rigid-flap-lag", "linear", mesh=SpanwiseMesh(5, 1))
    vm, jit = Shooting(), Shooting(jit=True)
    a = stability_point(ROTOR, OP, blade, method=vm)
    b = stability_point(ROTOR, OP, blade, method=jit)
    assert list((tmp_path / "jit").glob("shooting_*.so")), "no compiled library was used"
    assert abs(a.lag_mode.damping_per_s - b.lag_mode.damping_per_s) < 1e-13
    np.testing.assert_allclose(b.orbit.x_nodes, a.orbit.x_nodes, rtol=0, atol=1e-13)
    np.testing.assert_allclose(b.orbit.x_dense, a.orbit.x_dense, rtol=0, atol=1e-13)
    ma = np.sort_complex(np.array([m.multiplier for m in a.floquet.modes]))
    mb = np.sort_complex(np.array([m.multiplier for m in b.floquet.modes]))
    np.testing.assert_allclose(mb, ma, rtol=0, atol=1e-13)
    # a sweep step (Newton with the variational Jacobian) agrees as well
    a2 = stability_point(ROTOR, OP2, blade, method=vm, guess=a.orbit)
    b2 = stability_point(ROTOR, OP2, blade, method=jit, guess=b.orbit)
    assert b2.orbit.stats["jacobians"] >= 1
    assert abs(a2.lag_mode.damping_per_s - b2.lag_mode.damping_per_s) < 1e-13


def test_compiled_shooting_needs_adams():
    with pytest.raises(InputError, match="adams"):
        Shooting(jit=True, multistep="bdf")

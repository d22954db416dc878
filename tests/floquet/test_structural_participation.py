"""Which modes are structural does not depend on the units of the aerodynamic states
(casrotor.floquet.analysis.structural_participation, casrotor.floquet.labels rule 1).

A lightly damped lag oscillator (0.6/rev) drives three heavily damped first-order "stall"
states, which act back on it: the structure of a blade with dynamic stall in miniature. The
aerodynamic states are then expressed in other units, x_a -> s x_a. The system is the same, so
its modes, their labels and their participation factors must be the same; the share of the
eigenvector norm, used for the ranking before, moves with s (at s = 1e4 it is below 1e-6 for
the lag mode).
"""

import numpy as np
import pytest
import scipy.linalg

from casrotor.floquet.analysis import floquet_modes, structural_participation

PERIOD = 2 * np.pi
INTERVALS = 8


def _system(scale: float) -> np.ndarray:
    """State matrix for [q_lag, v_lag, a_1, a_2, a_3] with the stall states in units scaled by
    ``scale``: lag 0.6/rev with 2 % damping, stall decay rates 2, 3.5, 5 per unit time, coupled
    both ways with gains of order 0.1-1 (the numbers only need to make every mode mixed)."""
    w, zeta = 0.6, 0.02  # rad per unit time = per rev at T = 2 pi
    a = np.zeros((5, 5))
    a[0, 1] = 1.0
    a[1, 0], a[1, 1] = -w ** 2, -2 * zeta * w
    a[1, 2:] = [0.3, -0.2, 0.1]          # stall loads on the lag equation
    a[2:, 1] = [0.8, 1.0, -0.5]          # lag rate drives the stall states
    a[2:, 0] = [0.2, 0.0, 0.4]
    a[2:, 2:] = -np.diag([2.0, 3.5, 5.0])
    s = np.diag([1.0, 1.0, scale, scale, scale])
    return s @ a @ np.linalg.inv(s)


def _floquet(scale: float):
    step = scipy.linalg.expm(_system(scale) * PERIOD / INTERVALS)
    times = np.linspace(0.0, PERIOD, INTERVALS + 1)
    return floquet_modes(times, [step] * INTERVALS, 1.0, n_q=1,
                         state_kinds=("lag", "aero", "aero", "aero", "aero"))


@pytest.mark.parametrize("scale", [1e-4, 1e4])
def test_labels_and_shares_do_not_depend_on_the_units_of_the_stall_states(scale):
    base, scaled = _floquet(1.0), _floquet(scale)
    assert [m.label for m in scaled.modes] == [m.label for m in base.modes]
    # the shares are sums of |w_k v_k|, invariant to diagonal scaling exactly; 1e-9 allows the
    # eigen-solve's round-off on a matrix whose entries now span 8 decades
    for a, b in zip(base.modes, scaled.modes):
        assert b.participation["structural"] == pytest.approx(a.participation["structural"], abs=1e-9)
    lag = scaled.mode("lag-1")
    # multiplier 0.93: its eigenvalue is well conditioned under the scaling (the stall modes'
    # multipliers, 1e-6 to 1e-14, are known only to round-off relative to the matrix norm)
    assert lag.damping_per_s == pytest.approx(base.mode("lag-1").damping_per_s, rel=1e-9)
    assert lag.frequency_per_rev == pytest.approx(0.6, abs=0.05)
    assert lag.participation["structural"] > 0.5
    # the eigenvector-norm share moves with the units (why it was replaced): the lag mode's
    # stall components are multiplied by the scale
    lam, vec = np.linalg.eig(np.linalg.matrix_power(scipy.linalg.expm(_system(scale) * PERIOD / INTERVALS), INTERVALS))
    i = int(np.argmax(np.abs(lam.imag)))  # the lag pair is the only complex one
    norm_share = np.sum(np.abs(vec[:2, i]) ** 2) / np.sum(np.abs(vec[:, i]) ** 2)
    assert (norm_share < 1e-6) if scale > 1 else (norm_share > 1 - 1e-6)


def test_participation_factors_sum_to_one_and_pick_the_structural_states():
    """Two uncoupled blocks: a structural pair and one aerodynamic state. The structural
    eigenvalues are all structural (share 1), the aerodynamic one not at all (share 0)."""
    mono = scipy.linalg.block_diag(np.array([[0.9, -0.3], [0.3, 0.9]]), np.array([[1e-6]]))
    lam, left, right = scipy.linalg.eig(mono, left=True, right=True)
    share = structural_participation(left, right, 2)
    for value, multiplier in zip(share, lam):
        assert value == pytest.approx(1.0 if abs(multiplier) > 0.1 else 0.0, abs=1e-12)

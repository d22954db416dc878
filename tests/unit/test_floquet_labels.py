"""Mode labels when a structural pair has locked onto 1/2 per rev and split into two real
multipliers (the lag mode of a hingeless blade near mu = 0.5)."""

import numpy as np
import pytest

from casrotor.floquet.analysis import floquet_modes

PERIOD = 2 * np.pi


def _rotation(angle, radius):
    c, s = np.cos(angle), np.sin(angle)
    return radius * np.array([[c, -s], [s, c]])


def _monodromy(lag_multipliers):
    """States [q_lag, q_flap, v_lag, v_flap, a]: the lag block (q_lag, v_lag) has the given
    multipliers (a real pair, or a complex pair if given as one complex number), the flap block
    a complex pair, the aerodynamic state a real multiplier 0.3."""
    m = np.zeros((5, 5))
    if np.iscomplexobj(lag_multipliers):
        lam = complex(lag_multipliers)
        lag = _rotation(np.angle(lam), abs(lam))
    else:
        lag = np.diag(lag_multipliers)
    flap = _rotation(2 * np.pi * 0.1, 0.8)
    m[np.ix_([0, 2], [0, 2])] = lag
    m[np.ix_([1, 3], [1, 3])] = flap
    m[4, 4] = 0.3
    return m


def _modes(mono):
    kinds = ("lag", "flap", "lag", "flap", "aero")
    return floquet_modes(np.array([0.0, PERIOD]), [mono], 1.0, n_q=2, state_kinds=kinds)


def test_split_lag_pair_takes_one_slot_and_lag1_is_the_less_damped_half():
    res = _modes(_monodromy([-0.95, -0.6]))
    labels = {m.label: m for m in res.modes}
    assert set(labels) == {"lag-1", "lag-2", "flap-1", "aero-1"}
    # the half with |multiplier| 0.95 decides stability: it is lag-1
    assert labels["lag-1"].multiplier.real == pytest.approx(-0.95)
    assert labels["lag-1"].damping_per_s < labels["lag-2"].damping_per_s
    assert labels["lag-1"].frequency_per_rev == pytest.approx(0.5)
    # the flap pair is not pushed out to "aero" by the extra real multiplier
    assert labels["flap-1"].participation["flap"] == pytest.approx(1.0)
    assert labels["aero-1"].multiplier.real == pytest.approx(0.3)


def test_unsplit_pair_labels_unchanged():
    res = _modes(_monodromy(np.complex128(0.9 * np.exp(1j * 2 * np.pi * 0.4))))
    assert sorted(m.label for m in res.modes) == ["aero-1", "flap-1", "lag-1"]
    assert res.mode("lag-1").frequency_per_rev == pytest.approx(0.4)


def test_two_real_multipliers_of_opposite_sign_are_two_modes():
    """Real multipliers -0.9 and +0.6 are at 1/2 and 0 per rev: not one locked pair, so they
    use two structural slots and the weakest structural mode becomes aero."""
    res = _modes(_monodromy([-0.9, 0.6]))
    assert len([m for m in res.modes if m.label.startswith("lag")]) + \
        len([m for m in res.modes if m.label.startswith("flap")]) == 2

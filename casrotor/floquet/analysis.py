"""Floquet analysis of a periodic orbit: multipliers, exponents, damping, resolved frequencies.

The transition matrix over one period is kept as the product of the per-interval factors
Phi_k that the discretisation supplies (collocation: from its equations; shooting: from the
integrator's sensitivities). The multipliers are the eigenvalues of that product; the
eigenvectors are propagated through the factors to give each mode's history x_k = Phi(t_k, 0) v
at the mesh nodes, used to resolve the frequency and to identify the mode.

Conventions (reference.md section 3): multiplier Lambda, exponent eta = ln(Lambda)/T in units
of 1/psi (per radian of azimuth; T = 2 pi for a rotor), damping sigma = -Re(eta) Omega [1/s]
(positive = stable, the seed's sigma; ``rotor_speed_rad_s`` converts the time unit 1/Omega
to seconds), frequency Im(eta) T / (2 pi) [per rev when T = 2 pi], known only modulo 1/rev
from Lambda. It is resolved from the mode's periodic part p(t) = exp(-eta t) x(t): the
harmonic n with the most energy in p is added, so the reported frequency is that of the
dominant harmonic of the mode's motion in the rotating frame. The energy is the kinetic energy:
p is taken over the structural rates weighted by sqrt(M_ii) (``dof_weights``; the displacements
when the states carry no rates), so that a component in radians of twist (tiny inertia, large
amplitude) does not outweigh a flap component, and a sideband counts with its own frequency;
the same measure gives the mode's kind (casrotor.floquet.labels). Harmonics are resolved up to
the Nyquist limit of the mesh, K/2 per rev with K intervals: a mode above it is aliased.

Mode labels: casrotor.floquet.labels (structural or aerodynamic, kind by kinetic-energy
participation, ordinal by frequency). Following the modes along a sweep:
casrotor.floquet.tracking (eigenvector continuity, ``FloquetMode.vector``).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.linalg

from casrotor.errors import ModeNotFound
from casrotor.floquet.labels import label_modes


@dataclass(frozen=True)
class FloquetMode:
    """One Floquet mode. damping_per_s = -Re(eta) Omega (positive stable); frequency_per_rev:
    resolved, >= 0 (the conjugate partner is not listed separately); participation: share of
    each structural kind ("flap", "lag", "torsion") in the kinetic energy of the mode over the
    period (sum_k M_ii |dq_i/dt(t_k)|^2; the displacements when the states carry no rates), and
    "structural": the structural states' share of the mode's participation factors
    (``structural_participation``), which does not depend on the units of any state;
    shape: the same kinetic-energy share per structural dof; vector: the mode's structural
    state at t = 0 (displacements then rates, each times sqrt(M_ii)), complex, unit norm, phase
    fixed so that its largest component is real positive, conjugated with the mode when the
    frequency is made positive: the eigenvector compared along a sweep
    (casrotor.floquet.tracking). Neither shape nor vector is printed."""

    multiplier: complex
    exponent: complex
    damping_per_s: float
    frequency_per_rev: float
    harmonic_shift: int
    participation: dict
    label: str = ""
    shape: tuple = ()
    vector: tuple = ()

    @property
    def dominant_share(self) -> float:
        """The largest kind's share of the kinetic energy (1.0 if there is no kind)."""
        kinds = [v for k, v in self.participation.items() if k != "structural"]
        return float(max(kinds)) if kinds else 1.0

    @property
    def is_mixed(self) -> bool:
        """No kind has MIXED_SHARE (1/2) of the kinetic energy (casrotor.floquet.labels)."""
        from casrotor.floquet.labels import MIXED_SHARE
        return self.dominant_share < MIXED_SHARE

    def as_dict(self) -> dict:
        return {"label": self.label, "damping_per_s": self.damping_per_s,
                "frequency_per_rev": self.frequency_per_rev,
                "multiplier_re": float(self.multiplier.real), "multiplier_im": float(self.multiplier.imag),
                "exponent_re": float(self.exponent.real), "exponent_im": float(self.exponent.imag),
                "participation": {k: float(v) for k, v in self.participation.items()}}


@dataclass(frozen=True)
class FloquetResult:
    """All modes (one per conjugate pair or real multiplier), sorted by frequency, with the
    monodromy matrix and the accuracy indicators of the factor product."""

    modes: tuple
    monodromy: np.ndarray
    period: float
    rotor_speed_rad_s: float
    indicators: dict = field(default_factory=dict)

    def mode(self, label: str) -> FloquetMode:
        for m in self.modes:
            if m.label == label:
                return m
        raise ModeNotFound(f"no mode labelled {label!r}; labels: {', '.join(m.label for m in self.modes)}")

    @property
    def multipliers(self) -> np.ndarray:
        return np.linalg.eigvals(self.monodromy)


def product(factors) -> np.ndarray:
    """Phi_{K-1} ... Phi_1 Phi_0."""
    m = np.eye(factors[0].shape[0])
    for f in factors:
        m = f @ m
    return m


def _dominant_harmonic(history: np.ndarray, times: np.ndarray, eta: complex, period: float) -> int:
    """Harmonic n of the periodic part exp(-eta t) x(t) with the most energy (samples on
    [0, T), rows = times)."""
    k = len(times)
    periodic = np.exp(-eta * times)[:, None] * history
    spectrum = np.fft.fft(periodic, axis=0) / k
    energy = np.sum(np.abs(spectrum) ** 2, axis=1)
    n = int(np.argmax(energy))
    return n if n <= k // 2 else n - k


def floquet_modes(times, factors, rotor_speed_rad_s: float = 1.0, *, n_q: int | None = None,
                  state_kinds=None, state_scale=None, dof_weights=None) -> FloquetResult:
    """Floquet analysis from per-interval factors on the mesh ``times`` (K+1 values, 0..T).

    n_q: number of structural displacement states (the first n_q; their rates follow) used for
    frequency resolution and mode identification; all states if None. state_kinds: per-state
    kind labels (e.g. "flap", "lag", "aero"); state_scale: per-state scale dividing the history
    before participation is measured (None: unscaled); dof_weights: per-displacement weights
    (the diagonal of the structural mass matrix), so that participation is a share of kinetic
    energy rather than of amplitudes in mixed units (modal amplitudes, radians of twist). When
    the states hold the rates of the n_q displacements next (2 n_q <= number of states), the
    energy is taken from the rates (the kinetic energy); otherwise from the displacements."""
    times = np.asarray(times, dtype=float)
    period = float(times[-1] - times[0])
    mono = product(factors)
    lam, left, vec = scipy.linalg.eig(mono, left=True, right=True)
    nx = mono.shape[0]
    n_q = nx if n_q is None else n_q
    structural_share = structural_participation(left, vec, min(2 * n_q, nx))
    kinds = tuple(state_kinds) if state_kinds is not None else ("state",) * nx
    scale = np.ones(nx) if state_scale is None else np.asarray(state_scale, float)
    dofw = np.ones(n_q) if dof_weights is None else np.asarray(dof_weights, float)
    # Propagate every eigenvector through the factors: history[k] = Phi(t_k, 0) V.
    hist = np.empty((len(factors), nx, nx), dtype=complex)
    x = vec.astype(complex)
    for k, f in enumerate(factors):
        hist[k] = x
        x = f @ x
    closure = np.max(np.abs(x - vec * lam[None, :])) / max(np.max(np.abs(vec)), 1e-300)
    modes = []
    used = np.zeros(len(lam), bool)
    for i in np.argsort(-np.abs(lam)):
        if used[i]:
            continue
        used[i] = True
        li = lam[i]
        if abs(li.imag) > 1e-12 * max(abs(li), 1e-300):
            # mark the conjugate partner
            j = np.argmin(np.abs(lam - np.conj(li)) + used * 1e300)
            used[j] = True
        eta = np.log(li + 0j) / period
        h = hist[:, :, i] / scale[None, :]
        disp = h[:, :n_q]
        rates = h[:, n_q:2 * n_q] if 2 * n_q <= nx else disp
        n = _dominant_harmonic(rates * np.sqrt(np.abs(dofw))[None, :], times[:-1], eta, period)
        freq = eta.imag + n * 2.0 * np.pi / period
        flipped = freq < 0
        if flipped:
            freq, n, eta = -freq, -n, np.conj(eta)
            li = np.conj(li)
        weights = np.sum(np.abs(rates) ** 2, axis=0) * dofw
        total = max(np.sum(weights), 1e-300)
        part = {}
        for kind, wgt in zip(kinds[:n_q], weights):
            part[kind] = part.get(kind, 0.0) + wgt / total
        part["structural"] = float(structural_share[i])
        modes.append(FloquetMode(multiplier=complex(li), exponent=complex(eta),
                                 damping_per_s=float(-eta.real * rotor_speed_rad_s),
                                 frequency_per_rev=float(freq * period / (2 * np.pi)),
                                 harmonic_shift=int(n), participation=part,
                                 shape=tuple(float(v) for v in weights / total),
                                 vector=_mode_vector(h[0], n_q, nx, dofw, conjugate=flipped)))
    modes = label_modes(modes, min(2 * n_q, nx))
    return FloquetResult(modes=tuple(modes), monodromy=mono, period=period,
                         rotor_speed_rad_s=rotor_speed_rad_s,
                         indicators={"eigen_closure": float(closure), "n_factors": len(factors)})


def structural_participation(left, right, n_structural: int) -> np.ndarray:
    """Share of the first ``n_structural`` states in each eigenvalue's participation factors.

    The participation factor of state k in eigenvalue i is p_ki = w_ki^* v_ki / (w_i^H v_i),
    with v_i, w_i the right and left eigenvectors of the monodromy matrix (Perez-Arriaga,
    Verghese and Schweppe, IEEE Trans. PAS-101, 1982); the p_ki of one eigenvalue sum to 1.
    A change of units of the states, x -> S x with S diagonal, maps v_i -> S v_i and
    w_i -> S^-1 w_i and leaves every p_ki unchanged, so the share sum_{k structural} |p_ki| /
    sum_k |p_ki| compares structural and aerodynamic states without weighing modal amplitudes
    against circulation-like stall states. (The share of the eigenvector's norm, used before,
    depends on those units: at the flap-lag-torsion blade with the identified ONERA set at
    mu = 0.3 the lag mode had a norm share of 0.002 and lost its place to stall modes damped at
    200 1/s.) Taken at t = 0: the left eigenvectors at other phases would need the inverse
    transition, which is ill-conditioned for the heavily damped stall modes."""
    products = np.abs(np.conj(left) * right)
    norms = np.maximum(products.sum(axis=0), 1e-300)
    return products[:n_structural].sum(axis=0) / norms


def _mode_vector(x0, n_q: int, nx: int, dofw, conjugate: bool) -> tuple:
    """FloquetMode.vector from the scaled eigenvector x0 at t = 0: the structural states
    (displacements, then rates if present) times sqrt(M_ii), unit norm, largest component real
    positive, conjugated if the mode was."""
    n_s = 2 * n_q if 2 * n_q <= nx else n_q
    w = np.sqrt(np.abs(np.concatenate([dofw, dofw])[:n_s]))
    v = np.asarray(x0[:n_s], complex) * w
    if conjugate:
        v = np.conj(v)
    norm = np.linalg.norm(v)
    if norm == 0:
        return tuple(complex(c) for c in v)
    k = int(np.argmax(np.abs(v)))
    v = v / norm * np.exp(-1j * np.angle(v[k]))
    return tuple(complex(c) for c in v)


def best_match(reference: FloquetMode, candidates) -> FloquetMode:
    """The candidate most like ``reference``: smallest distance between energy shapes (per-dof
    kinetic-energy shares, 0..sqrt(2)) plus frequency difference [per rev]. Used to follow a
    mode from one point of a sweep to the next."""
    def distance(m):
        shape = np.linalg.norm(np.subtract(m.shape, reference.shape)) if m.shape and reference.shape else 0.0
        return shape + abs(m.frequency_per_rev - reference.frequency_per_rev)
    return min(candidates, key=distance)

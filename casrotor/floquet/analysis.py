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
harmonic n with the most energy in p (over the structural displacements) is added, so the
reported frequency is that of the dominant harmonic of the mode's motion in the rotating frame.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass(frozen=True)
class FloquetMode:
    """One Floquet mode. damping_per_s = -Re(eta) Omega (positive stable); frequency_per_rev:
    resolved, >= 0 (the conjugate partner is not listed separately); participation: share of
    each structural kind ("flap", "lag", "torsion") in the displacement part of the mode, and
    "structural": the share of structural states in the whole (scaled) eigenvector history;
    shape: the kinetic-energy share of each structural dof (for tracking along a sweep)."""

    multiplier: complex
    exponent: complex
    damping_per_s: float
    frequency_per_rev: float
    harmonic_shift: int
    participation: dict
    label: str = ""
    shape: tuple = ()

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
        raise KeyError(f"no mode labelled {label!r}; labels: {[m.label for m in self.modes]}")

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
    energy rather than of amplitudes in mixed units (modal amplitudes, radians of twist)."""
    times = np.asarray(times, dtype=float)
    period = float(times[-1] - times[0])
    mono = product(factors)
    lam, vec = np.linalg.eig(mono)
    nx = mono.shape[0]
    n_q = nx if n_q is None else n_q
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
        n = _dominant_harmonic(disp, times[:-1], eta, period)
        freq = eta.imag + n * 2.0 * np.pi / period
        if freq < 0:
            freq, n, eta = -freq, -n, np.conj(eta)
            li = np.conj(li)
        weights = np.sum(np.abs(disp) ** 2, axis=0) * dofw
        total = max(np.sum(weights), 1e-300)
        part = {}
        for kind, wgt in zip(kinds[:n_q], weights):
            part[kind] = part.get(kind, 0.0) + wgt / total
        whole = np.sum(np.abs(h) ** 2)
        part["structural"] = float(np.sum(np.abs(h[:, :2 * n_q]) ** 2) / max(whole, 1e-300))
        modes.append(FloquetMode(multiplier=complex(li), exponent=complex(eta),
                                 damping_per_s=float(-eta.real * rotor_speed_rad_s),
                                 frequency_per_rev=float(freq * period / (2 * np.pi)),
                                 harmonic_shift=int(n), participation=part,
                                 shape=tuple(float(v) for v in weights / total)))
    modes = _label(modes, n_q)
    return FloquetResult(modes=tuple(modes), monodromy=mono, period=period,
                         rotor_speed_rad_s=rotor_speed_rad_s,
                         indicators={"eigen_closure": float(closure), "n_factors": len(factors)})


def _label(modes, n_structural: int):
    """Label modes. The ``n_structural`` modes (one per structural degree of freedom; a
    conjugate pair counts once) with the largest share of structural states in their history
    are structural: each takes the kind ("flap", "lag", "torsion") with the largest
    participation, numbered by frequency ("lag-1", "flap-2"). The rest are aerodynamic
    ("aero-N"). Ranking rather than a fixed threshold keeps this independent of how the
    aerodynamic states are scaled.

    A structural pair can lock onto a multiple of 1/2 per rev in forward flight: its two
    complex multipliers meet on the real axis and split into two real ones of different
    magnitude (the lag mode near mu = 0.5). Such a split pair is one degree of freedom: its
    two halves share one slot, and within a kind, modes of equal frequency are numbered from
    the least damped, so "lag-1" is the half that decides stability."""
    from dataclasses import replace
    order = sorted(range(len(modes)), key=lambda i: -modes[i].participation.get("structural", 1.0))
    kinds_of = [_dominant_kind(m) for m in modes]
    share = [m.participation.get("structural", 1.0) for m in modes]
    structural, slots = set(), 0
    for i in order:
        # the other half of a split pair already chosen: the two eigenvectors span the same
        # structural subspace, so their structural shares are alike (factor 2 allowed)
        partner = any(_split_partners(modes[i], modes[j]) and kinds_of[i] == kinds_of[j]
                      and share[i] >= 0.5 * share[j] for j in structural)
        if partner:
            structural.add(i)
        elif slots < n_structural:
            structural.add(i)
            slots += 1
    out = [None] * len(modes)
    groups: dict = {}
    for idx, m in enumerate(modes):
        kind = kinds_of[idx] if idx in structural else "aero"
        groups.setdefault(kind, []).append(idx)
    for kind, idxs in groups.items():
        idxs.sort(key=lambda i: (round(modes[i].frequency_per_rev, 9), modes[i].damping_per_s))
        for rank, i in enumerate(idxs, start=1):
            out[i] = replace(modes[i], label=f"{kind}-{rank}")
    return sorted(out, key=lambda m: (m.label.split("-")[0] == "aero", m.label.split("-")[0],
                                      m.frequency_per_rev))


def _dominant_kind(mode: FloquetMode) -> str:
    kinds = {k: v for k, v in mode.participation.items() if k != "structural"}
    return max(kinds, key=kinds.get) if kinds else "mode"


def _split_partners(a: FloquetMode, b: FloquetMode) -> bool:
    """Both multipliers real, of the same sign, at the same resolved frequency: the two halves
    of a pair locked onto a multiple of 1/2 per rev."""
    real = lambda m: abs(m.multiplier.imag) <= 1e-12 * max(abs(m.multiplier), 1e-300)  # noqa: E731
    return (real(a) and real(b) and np.sign(a.multiplier.real) == np.sign(b.multiplier.real)
            and abs(a.frequency_per_rev - b.frequency_per_rev) < 1e-9)


def best_match(reference: FloquetMode, candidates) -> FloquetMode:
    """The candidate most like ``reference``: smallest distance between energy shapes (per-dof
    kinetic-energy shares, 0..sqrt(2)) plus frequency difference [per rev]. Used to follow a
    mode from one point of a sweep to the next."""
    def distance(m):
        shape = np.linalg.norm(np.subtract(m.shape, reference.shape)) if m.shape and reference.shape else 0.0
        return shape + abs(m.frequency_per_rev - reference.frequency_per_rev)
    return min(candidates, key=distance)

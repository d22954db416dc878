"""Mode labels of one Floquet analysis: which modes are structural, of which kind, and their
ordinal number within the kind.

The rule (docs/theory/blade_model_and_floquet.md, "Mode identification"):

1. **Structural or aerodynamic.** Every eigenvalue of the monodromy matrix belongs to one
   state direction; the structural states (displacements and rates, 2 n_q of them) own 2 n_q
   eigenvalues. The modes are ranked by the structural states' share of their participation
   factors (``participation["structural"]``, casrotor.floquet.analysis.
   structural_participation: products of left and right eigenvector components, unchanged by
   any rescaling of the states) and taken in that order while the budget of 2 n_q eigenvalues
   lasts: a complex pair costs 2, a real multiplier 1. The rest are aerodynamic (stall or
   inflow states) and are labelled ``aero-N``, numbered by frequency. Participation factors
   rather than eigenvector norms, and ranking rather than a fixed threshold, keep this
   independent of the units of the aerodynamic states; counting eigenvalues rather than modes makes a structural pair that has split
   into two real multipliers (locked onto a multiple of 1/2 per rev) cost what it cost before
   the split, so no structural mode is pushed out to ``aero`` by the split (with linear
   aerodynamics, which has no aerodynamic states, no mode is ever labelled ``aero``).
2. **Kind.** A structural mode takes the kind (flap, lag, torsion) with the largest share of
   its kinetic energy, sum over the period of M_ii |dq_i/dt|^2 summed over the dofs i of that
   kind (M_ii: the diagonal of the structural mass matrix; ``participation``). The rates, not
   the displacements, are used: a Floquet mode of a periodic system carries sidebands at
   eta + i n/rev, and weighting the displacement by M_ii counts each harmonic without its
   frequency squared: a 1.2/rev flap sideband of a 9.2/rev torsion mode is overweighted by
   (9.2/1.2)^2 = 59 against the twist. The rates weight each harmonic by its own frequency
   squared, which is the kinetic energy.
   **Mixed modes**: the label is always the dominant kind, even when its share is below 1/2
   (``FloquetMode.dominant_share``; ``is_mixed`` below MIXED_SHARE). A separate "mixed" label
   was rejected: it would change a mode's label, and the ordinal numbers of every other mode of
   its kind, each time a share crosses a threshold, which is exactly the instability along a
   sweep that tracking must catch; and the modes that would be "mixed" are often the ones a
   user asks about (lag-2 and torsion-1 of the elastic blade with dynamic stall at mu = 0.5
   have shares 0.38 and 0.44). Where the dominant kind of a mixed mode flips along a sweep,
   casrotor.floquet.tracking flags the label change.
3. **Ordinal.** Within a kind, the modes are numbered 1, 2, ... by resolved frequency (ties:
   the less damped first): a kind's n-th mode is the n-th by frequency among the modes
   dominated by that kind. A split pair (two real structural multipliers of the same kind and
   sign) is one degree of freedom and takes one number: the less damped half is ``kind-n``
   (so ``lag-1`` is the half that decides stability) and the other half ``kind-nb``. The real
   multipliers of one kind and sign are sorted by frequency (then damping) and paired in that
   order; an odd one left over (a real, non-oscillating structural mode) is numbered alone.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

#: Dominant kinetic-energy share below which a mode is reported as mixed (``is_mixed``): two
#: kinds then share the energy within a factor of 1 (1/2 : 1/2 at worst for two kinds).
MIXED_SHARE = 0.5

KINDS = ("flap", "lag", "torsion")


def is_real(mode) -> bool:
    """Multiplier on the real axis (to the relative 1e-12 of the eigen-solve)."""
    return abs(mode.multiplier.imag) <= 1e-12 * max(abs(mode.multiplier), 1e-300)


def dominant_kind(mode) -> str:
    """The kind with the largest participation ("mode" if the mode has none)."""
    kinds = {k: v for k, v in mode.participation.items() if k != "structural"}
    return max(kinds, key=kinds.get) if kinds else "mode"


def structural_set(modes, n_structural_states: int) -> set:
    """Indices of the structural modes: by structural share, until the budget of
    ``n_structural_states`` eigenvalues is used (complex pair 2, real multiplier 1)."""
    order = sorted(range(len(modes)), key=lambda i: -modes[i].participation.get("structural", 1.0))
    chosen, budget = set(), n_structural_states
    for i in order:
        cost = 1 if is_real(modes[i]) else 2
        if cost <= budget:
            chosen.add(i)
            budget -= cost
        if budget == 0:
            break
    return chosen


def _units(idxs, modes):
    """Group the modes of one kind into degrees of freedom: each complex mode alone, real
    multipliers of the same sign paired in order of (frequency, damping). Returns a list of
    index lists, the less damped half first."""
    key = lambda i: (round(modes[i].frequency_per_rev, 9), modes[i].damping_per_s)  # noqa: E731
    units = [[i] for i in idxs if not is_real(modes[i])]
    for sign in (1.0, -1.0):
        reals = sorted((i for i in idxs if is_real(modes[i]) and np.sign(modes[i].multiplier.real) == sign),
                       key=key)
        for k in range(0, len(reals), 2):
            units.append(sorted(reals[k:k + 2], key=lambda i: modes[i].damping_per_s))
    units.sort(key=lambda u: key(u[0]))
    return units


def label_modes(modes, n_structural_states: int) -> list:
    """The modes with their labels (rule in the module docstring), structural kinds first in
    alphabetical order, aero last, each by frequency."""
    structural = structural_set(modes, n_structural_states)
    groups: dict = {}
    for idx, m in enumerate(modes):
        groups.setdefault(dominant_kind(m) if idx in structural else "aero", []).append(idx)
    out = [None] * len(modes)
    for kind, idxs in groups.items():
        if kind == "aero":
            idxs.sort(key=lambda i: (round(modes[i].frequency_per_rev, 9), modes[i].damping_per_s))
            units = [[i] for i in idxs]
        else:
            units = _units(idxs, modes)
        for rank, unit in enumerate(units, start=1):
            for half, i in enumerate(unit):
                out[i] = replace(modes[i], label=f"{kind}-{rank}" + ("b" if half else ""))
    return sorted(out, key=lambda m: (m.label.split("-")[0] == "aero", m.label.split("-")[0],
                                      m.frequency_per_rev, m.label))


def primary_label(label: str) -> str:
    """The degree of freedom a label belongs to: "lag-1b" (other half of a split pair) ->
    "lag-1"."""
    return label[:-1] if label.endswith("b") else label

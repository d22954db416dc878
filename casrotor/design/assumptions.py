"""The unknowns of the nominal rotor: every number of models/experimental_rotor.toml that the
seed's Table 1 does not fix, with a plausible range and the reason for it (issue 15).

Each Unknown names its nominal value *as read from the rotor* (never a copy of it), a closed
range [low, high] (or, for a discrete choice, the allowed values), the unit and the reason.
casrotor.design.variants turns a set of values into a rotor (re-identifying the root springs so
that Table 1 still holds); scripts/assumption_study.py samples the ranges. docs/assumptions.md
prints this table with the sources.

Sources used for the ranges (facts only):
- Sheldahl and Klimas, SAND80-2114 (1981), NACA 0012 tables at Re 1.6e5 and 3.6e5: C_d at
  alpha = 0 is 0.0103 resp. 0.0079, and the drag rise of stall begins near 10-11 deg resp.
  13-14 deg; i.e. over the rotor's Re 1-3e5 the stall angle moves by about 3 deg and C_d0 by
  about 0.003.
- Jacobs and Clay, NACA Report 530 (1935): NACA 23012 at Re 1-8e6 (zero-lift angle about
  -1.2 deg, very small C_m0): the high-Re limit of cl0 and cm0.
- The Lock number of conventional blades is 3 to 12 (e.g. the Lock-number summary page cited
  in docs/assumptions.md); Froude-unscaled small model rotors with light blades sit in the
  middle of that range.
- Effective hinge offsets of hingeless rotors: 0.1-0.2 R (e.g. the Lynx, 17 % R, quoted in
  docs/assumptions.md).
Where no source was found the range is an engineering judgement and says so.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from casrotor.errors import InputError


@dataclass(frozen=True)
class Unknown:
    """One unknown of the rotor: name, unit, range and the reason.

    low/high: the range ends (continuous unknowns); choices: the allowed values of a discrete
    unknown (then low/high are None). applies: which models it changes (a note for the tables).
    reidentify: what is re-identified to keep Table 1 when it moves.
    """

    name: str
    unit: str
    low: float | None
    high: float | None
    reason: str
    applies: str
    reidentify: str = "nothing (Table 1 frequencies do not depend on it)"
    choices: tuple = ()

    @property
    def discrete(self) -> bool:
        return bool(self.choices)

    @property
    def ends(self) -> tuple:
        """The values the one-at-a-time study runs: the range ends, or every choice."""
        return tuple(self.choices) if self.discrete else (self.low, self.high)

    def contains(self, value) -> bool:
        if self.discrete:
            return value in self.choices
        return self.low <= float(value) <= self.high


UNKNOWNS = (
    Unknown("lock_number", "-", 4.0, 8.0,
            "the blade mass and inertia are not available (seed Ref. 4); conventional blades have "
            "gamma = 3-12, light model blades sit in the middle; 5 is the nominal assumption",
            "every structure and theory",
            "the blade mass per length moves; every spring rate and stiffness scales with it, so "
            "every frequency per rev is unchanged"),
    Unknown("hinge_offset", "1/R", 0.05, 0.125,
            "the effective hinge offset of the seed's spring model is in its Ref. 4; hingeless "
            "rotors have 0.1-0.2 R (the Lynx: 17 %), but Table 1 itself caps it: a nonnegative "
            "flap spring needs 1 + 3 e/(2 (1 - e)) <= 1.105^2, i.e. e_h <= 0.128",
            "rigid flap-lag blade (the elastic tables are not re-identified here)",
            "rigid root springs K_beta, K_zeta from nu^2 = K/(I_b Omega^2) + centrifugal term"),
    Unknown("cd0", "-", 0.008, 0.013,
            "NACA 0012 at Re 1.6e5 / 3.6e5: C_d(0) = 0.0103 / 0.0079 (SAND80-2114); the 23012 "
            "table at Re 2e5 gives 0.0102; a rough model blade raises it",
            "linear theory C_d0 and the same increment on the static table's drag"),
    Unknown("stall_angle_shift_deg", "deg", -2.0, 2.0,
            "the stall angle of a 12 % section moves by about 3 deg between Re 1.6e5 and 3.6e5 "
            "(SAND80-2114); the table is NeuralFoil at Re 2e5, not measured",
            "quasisteady (and dynamic-stall) static tables: the stall break and C_l,max move, "
            "the attached part is kept"),
    Unknown("cl0", "-", 0.10, 0.20,
            "the table's cl(0) = 0.17 carries a low-Re kink; NACA Report 530's zero-lift angle "
            "-1.2 deg gives about 0.12 at high Re",
            "linear theory C_l0 and the same increment on the table's forward-flow lift"),
    Unknown("cm0", "-", -0.020, 0.0,
            "the 230 mean line has a very small C_m0 at high Re (NACA Report 530); the Re 2e5 "
            "table gives -0.012",
            "linear theory C_m0 and the same increment on the table's forward-flow moment"),
    Unknown("lag_damping_ratio", "-", 0.0, 0.005,
            "the seed reports no structural damping; flexures and bolted blade roots of model "
            "rotors have a few tenths of a percent of critical (engineering judgement: no "
            "measured value for this rotor was found)",
            "rigid flap-lag blade (fraction of critical of the nonrotating lag mode)"),
    Unknown("hinge_sequence", "-", None, None,
            "the seed does not state the hinge order of its rigid model (its Refs. 1, 8)",
            "rigid flap-lag blade", choices=("lag-flap", "flap-lag")),
    Unknown("flexure_length", "1/R", 0.03, 0.08,
            "the flexure length of the test rotor is not available; from 0.08 R on, a uniform "
            "flexure misses the spring model's second lag frequency by 1 % or more "
            "(scripts/identify_structure.py)",
            "modified flap-lag-torsion model",
            "e_1 and the flexure stiffnesses (scripts/identify_structure.py; not run in the study)"),
    Unknown("polar_gyration_per_chord", "-", 0.20, 0.30,
            "I_p = m k_m^2; rotor-blade sections have k_m = 0.2-0.3 c; Table 1 cannot identify it "
            "(frequencies depend on GJ/I_p, K_phi/I_p only)",
            "flap-lag-torsion and modified models",
            "GJ, K_phi and the flexure GJ scale with I_p (casrotor.design.flexure_variants."
            "with_polar_gyration; the Table 1 frequencies move by at most 0.32 %); in the elastic "
            "study (scripts/assumption_study.py --elastic)"),
    Unknown("onera_set", "-", None, None,
            "no oscillating-airfoil data for the 23012 at Re 2e5: the NACA 0012 literature "
            "forms (the default) or the casrotor-identified NACA 0012 laws",
            "dynamic-stall theory", choices=("naca23012", "naca23012_identified")),
)

# The unknowns the rigid-blade study varies (scripts/assumption_study.py): the others need the
# elastic models (re-identification by least squares, minutes per variant) or dynamic stall;
# the elastic study (--elastic) varies its own list (ELASTIC_UNKNOWNS of the script).
RIGID_STUDY = ("lock_number", "hinge_offset", "cd0", "stall_angle_shift_deg", "cl0", "cm0",
               "lag_damping_ratio", "hinge_sequence")


def unknown(name: str) -> Unknown:
    for u in UNKNOWNS:
        if u.name == name:
            return u
    raise InputError(f"unknown rotor unknown {name!r}; choose from {', '.join(u.name for u in UNKNOWNS)}")


def nominal_values(rotor) -> dict:
    """{name: value} of every unknown on ``rotor`` (the rotor file's numbers; the table shift is
    0 by definition, the flexure length, gyration radius and ONERA set from the elastic tables
    and defaults)."""
    extra = rotor.extra
    mod = extra.get("modified_model", {})
    el = extra.get("elastic_blade", {})
    m0, c = rotor.blade.mass_per_length_kg_m, rotor.geometry.chord_m
    k_m = math.sqrt(el["polar_inertia_kg_m"] / m0) / c if "polar_inertia_kg_m" in el else math.nan
    return {"lock_number": rotor.lock_number, "hinge_offset": rotor.geometry.hinge_offset,
            "cd0": rotor.airfoil.cd0, "stall_angle_shift_deg": 0.0, "cl0": rotor.airfoil.cl0,
            "cm0": rotor.airfoil.cm0, "lag_damping_ratio": rotor.springs.lag_damping_ratio,
            "hinge_sequence": rotor.springs.hinge_sequence,
            "flexure_length": float(mod.get("flexure_length", math.nan)),
            "polar_gyration_per_chord": k_m, "onera_set": rotor.airfoil.name}


def check_ranges(rotor) -> list:
    """Messages for every unknown whose range does not contain the rotor's nominal value (empty
    when all do) and for malformed ranges."""
    bad = []
    nominal = nominal_values(rotor)
    for u in UNKNOWNS:
        if not u.discrete and not (u.low < u.high):
            bad.append(f"{u.name}: empty range [{u.low}, {u.high}]")
            continue
        v = nominal[u.name]
        if not u.contains(v):
            bad.append(f"{u.name}: nominal {v!r} outside {u.ends}")
    return bad


def ranges_markdown(rotor) -> str:
    """The range table of docs/assumptions.md."""
    nominal = nominal_values(rotor)
    out = ["| unknown | unit | nominal | range | changes | re-identified to keep Table 1 | reason |",
           "|---|---|---|---|---|---|---|"]
    for u in UNKNOWNS:
        v = nominal[u.name]
        rng = " / ".join(u.choices) if u.discrete else f"{u.low:g} .. {u.high:g}"
        nv = v if isinstance(v, str) else f"{v:.4g}"
        out.append(f"| `{u.name}` | {u.unit} | {nv} | {rng} | {u.applies} | {u.reidentify} | {u.reason} |")
    return "\n".join(out) + "\n"


def latin_hypercube(n: int, seed: int, names=RIGID_STUDY) -> list:
    """n space-filling variants {name: value} of the joint range of ``names`` (a Latin hypercube,
    scipy.stats.qmc, seeded); a discrete unknown takes choice floor(u * n_choices)."""
    from scipy.stats import qmc
    out = []
    for row in qmc.LatinHypercube(d=len(names), seed=seed).random(n):
        v = {}
        for x, name in zip(row, names):
            k = unknown(name)
            v[name] = (k.choices[min(int(x * len(k.choices)), len(k.choices) - 1)] if k.discrete
                       else k.low + float(x) * (k.high - k.low))
        out.append(v)
    return out

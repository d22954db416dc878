"""What the seed's Figs. 6-10 compute: the five structural analyses, the three aerodynamic
theories, the run settings (FigureSettings) and one continuation branch as plain data
(BranchSpec).

The five analyses are the seed's (Barwey and Gaonkar 1994, Results, items 1-5): rigid
flap-lag; elastic flap-lag; flap-lag-torsion spring model with G = 0 and with G = 1; modified
flap-lag-torsion. The conditions are the seed's: alpha_s = 16 deg, R = 0, theta0 = 0 and 3 deg.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from casrotor.blade.defaults import default_intervals, default_spanwise
from casrotor.blade.solve_budgets import default_max_iter
from casrotor.errors import InputError


@dataclass(frozen=True)
class Analysis:
    """One structural analysis of the seed's Figs. 6-10 (with its line style in the figures)."""

    key: str
    structure: str
    G: float | None  # None: the structure has no G
    label: str
    color: str
    linestyle: tuple | str


ANALYSES = (
    Analysis("rigid-flap-lag", "rigid-flap-lag", None, "rigid flap-lag", "tab:gray", "-"),
    Analysis("flap-lag", "flap-lag", None, "flap-lag", "tab:blue", "--"),
    Analysis("flt-G0", "flap-lag-torsion", 0.0, "flap-lag-torsion, G = 0", "tab:green", "-."),
    Analysis("flt-G1", "flap-lag-torsion", 1.0, "flap-lag-torsion, G = 1", "tab:red", ":"),
    Analysis("modified-flt", "modified-flap-lag-torsion", None, "modified flap-lag-torsion",
             "tab:purple", (0, (5, 1, 1, 1, 1, 1))),
)
# Not in the seed's figures, but in its text: G = 0.63 "almost identical" to the modified model.
EXTRA_ANALYSES = (
    Analysis("flt-G0.63", "flap-lag-torsion", 0.63, "flap-lag-torsion, G = 0.63", "tab:olive", (0, (1, 2))),
)
ANALYSIS_BY_KEY = {a.key: a for a in ANALYSES + EXTRA_ANALYSES}
THEORIES = ("linear", "quasisteady", "dynamic-stall")          # the seed's three
# Beyond the seed, computed on request (--theories ...,beddoes-leishman): drawn as a fourth
# curve in Figs. 9 and 10; the statements judge the seed's three only.
EXTRA_THEORIES = ("beddoes-leishman",)
ALL_THEORIES = THEORIES + EXTRA_THEORIES
THEORY_LABELS = {"linear": "refined linear theory", "quasisteady": "quasisteady stall theory",
                 "dynamic-stall": "dynamic stall theory",
                 "beddoes-leishman": "Beddoes-Leishman (HGM) dynamic stall"}
AERO_PANELS = ("flt-G1", "flt-G0", "modified-flt")  # Figs. 9 and 10, panels a, b, c
# --quick: every analysis with refined linear theory, and the rigid blade with the stall theories
QUICK_BRANCHES = tuple((a.key, "linear") for a in ANALYSES) + (
    ("rigid-flap-lag", "quasisteady"), ("rigid-flap-lag", "dynamic-stall"))


def _mu_grid(stop: float, step: float) -> tuple:
    """0, step, .., stop (rounded to 10 digits, so 0.1 * 3 is 0.3 in the CSV)."""
    n = int(math.floor(stop / step + 1e-9)) + 1
    return tuple(round(i * step, 10) for i in range(n))


@dataclass(frozen=True)
class FigureSettings:
    """What to compute. ``analyses``: keys of ANALYSES; ``theories``: of THEORIES; collocation
    mesh ``intervals`` x ``degree``; ``mesh_check``: re-solve each converged point on a mesh of
    half the intervals and report |change of damping| per mode as ``accuracy_per_s`` (NaN when
    off); ``rotor``: rotor file or shipped name (None: the nominal experimental rotor).
    ``intervals`` None: the default of each branch's theory (casrotor.blade.defaults: 40
    linear, 80 quasisteady and dynamic stall). ``jit``: the branches' collocation evaluates
    the blade equations by compiled C (casrotor.periodic.compiled; same numbers to ~1e-9)."""

    mus: tuple = _mu_grid(0.55, 0.05)
    collectives_deg: tuple = (0.0, 3.0)
    alpha_s_deg: float = 16.0
    coupling: float = 0.0
    analyses: tuple = tuple(a.key for a in ANALYSES)
    theories: tuple = THEORIES
    intervals: int | None = None
    degree: int = 4
    scheme: str = "legendre"
    max_iter: int | None = None        # None: the theory's limit (casrotor.blade.solve_budgets)
    elements: int | None = None        # spanwise quadrature; None: the theory's default
    gauss_points: int | None = None    # (casrotor.blade.defaults.DEFAULT_SPANWISE)
    mesh_check: bool = True
    rotor: str | None = None
    name: str = "full"
    branches: tuple | None = None  # explicit (analysis, theory) pairs; None: the product
    verbose: bool = False  # one progress line per point on stderr
    jit: bool = False
    # the whole rotor as an extra curve set (issue 18): "dynamic" solves, at every converged
    # blade point, the rotor of ``n_blades`` (None: the rotor file's) with Pitt-Peters inflow
    # by the route ``frame`` (casrotor.rotorsystem.stability); "uniform": the blade alone
    inflow: str = "uniform"
    n_blades: int | None = None
    frame: str | None = None
    rotor_level: bool = False   # the rotor also with uniform inflow (N copies of the blade)

    def __post_init__(self):
        if self.inflow not in ("uniform", "dynamic"):
            raise InputError(f"inflow must be uniform or dynamic, got {self.inflow!r}")
        if self.branches is not None:
            object.__setattr__(self, "branches", tuple(tuple(b) for b in self.branches))
            for b in self.branches:
                if len(b) != 2:
                    raise InputError(f"a branch is an (analysis, theory) pair, got {b!r}")
        for k in set(self.analyses) | {b[0] for b in self.branches or ()}:
            if k not in ANALYSIS_BY_KEY:
                raise InputError(f"unknown analysis {k!r}; choose from {', '.join(ANALYSIS_BY_KEY)}")
        for t in set(self.theories) | {b[1] for b in self.branches or ()}:
            if t not in ALL_THEORIES:
                raise InputError(f"unknown aero theory {t!r}; choose from {', '.join(ALL_THEORIES)}")
        if not self.mus or any(not (0.0 <= m <= 1.0) for m in self.mus):
            raise InputError(f"advance ratios must lie in [0, 1], got {self.mus!r}")
        if list(self.mus) != sorted(self.mus):
            raise InputError("advance ratios must be increasing (each branch is a continuation in mu)")

    @classmethod
    def full(cls, **changes) -> "FigureSettings":
        """The seed's grid: mu = 0, 0.05, .., 0.55, all 30 branches, the default mesh of each
        theory (N x 4, N = 40 linear, 80 stall) with mesh check."""
        return replace(cls(), **changes)

    @classmethod
    def quick(cls, **changes) -> "FigureSettings":
        """A coarse run for tests and a first look: mu = 0, 0.1, .., 0.5 on a 16 x 3 mesh, no
        mesh check, the branches QUICK_BRANCHES (a subset that runs in a minute or two)."""
        base = cls(mus=_mu_grid(0.5, 0.1), intervals=16, degree=3, mesh_check=False, name="quick",
                   branches=QUICK_BRANCHES)
        return replace(base, **changes)

    def pairs(self) -> tuple:
        """(analysis, theory) pairs to compute: ``branches`` if given, else every analysis
        with every theory."""
        if self.branches is not None:
            return tuple(self.branches)
        return tuple((k, t) for k in self.analyses for t in self.theories)

    def spanwise(self, aero: str) -> tuple:
        """(elements, Gauss points) of theory ``aero``'s branches."""
        default = default_spanwise(aero)
        return (self.elements or default.elements, self.gauss_points or default.points)

    def branch_specs(self) -> list:
        """Independent branches, most expensive first (better load balance)."""
        specs = []
        for key, aero in self.pairs():
            a = ANALYSIS_BY_KEY[key]
            for theta0 in self.collectives_deg:
                specs.append(BranchSpec(key, a.structure, a.G, aero, float(theta0),
                                        self.alpha_s_deg, self.coupling, tuple(self.mus),
                                        self.intervals or default_intervals(aero), self.degree, self.scheme,
                                        self.max_iter or default_max_iter(aero), *self.spanwise(aero), self.mesh_check,
                                        self.rotor, self.verbose, self.jit, *self.rotor_fields()))
        return sorted(specs, key=lambda s: -s.cost_estimate())

    def rotor_fields(self) -> tuple:
        """(inflow, n_blades, frame) of each BranchSpec: ("uniform", 0, None) for the blade
        alone; n_blades 0 there, else the given count or the rotor file's (resolved here so
        the branch files name it)."""
        if self.inflow == "uniform" and not self.rotor_level:
            return ("uniform", 0, None)
        if self.n_blades:
            return (self.inflow, int(self.n_blades), self.frame)
        from casrotor.rotor import load_rotor
        rotor = load_rotor(self.rotor) if self.rotor else load_rotor()
        return (self.inflow, int(rotor.geometry.n_blades), self.frame)


@dataclass(frozen=True)
class BranchSpec:
    """One continuation branch, as plain data (sent to worker processes)."""

    analysis: str
    structure: str
    G: float | None
    aero: str
    theta0_deg: float
    alpha_s_deg: float
    coupling: float
    mus: tuple
    intervals: int
    degree: int
    scheme: str
    max_iter: int
    elements: int
    gauss_points: int
    mesh_check: bool
    rotor: str | None
    verbose: bool = False
    jit: bool = False
    inflow: str = "uniform"     # "dynamic" (or n_blades > 0): also the whole rotor at each point
    n_blades: int = 0           # 0: the blade alone
    frame: str | None = None

    @property
    def rotor_level(self) -> bool:
        return self.n_blades > 0

    @property
    def key(self) -> tuple:
        return (self.analysis, self.aero, float(self.theta0_deg))

    def cost_estimate(self) -> float:
        """A rough relative cost, used only to order the branches (most expensive first)."""
        aero = {"linear": 1.0, "quasisteady": 2.5, "dynamic-stall": 8.0, "beddoes-leishman": 5.0}[self.aero]
        struct = 0.15 if self.structure == "rigid-flap-lag" else 1.0
        rotor = 3.0 if self.rotor_level else 1.0
        return aero * struct * rotor * len(self.mus) * (1.5 if self.mesh_check else 1.0)

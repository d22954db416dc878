"""The data side of the ONERA identification (casrotor.aero.identification): the measured
frames, the table of free parameters with their bounds, the map between OneraCoefficients and the
parameter vector, and the coefficient file written from a fit.

Frames: alpha = mean + amp sin(k tau) [deg], tau = V t / b, Mach M; each digitised point keeps
the stroke of its digitisation order (oscillation.digitised_upstroke) and sits at the phase
phi = asin(s) (upstroke) or pi - asin(s) (downstroke), s = (alpha - mean) / amp clipped to
[-1, 1] (stroke_phase; the convention of oscillation.loop_errors). Parameters: the polynomial
laws in dCz^2 of onera.py, bounded so every stalled mode stays damped
(docs/theory/dynamic_stall_fit.md). The NLP that uses them is casrotor.aero.identification.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np

from casrotor.errors import InputError
from casrotor.aero.onera import Law, OneraCoefficients
from casrotor.aero.oscillation import (COEFFICIENTS, Oscillation, digitised_upstroke, mcalister_frame,
                                       mcalister_points)

__all__ = ["COUPLINGS", "DAMPING_PAIRS", "DEFAULT_FREE", "DEFAULT_PRIOR", "DEFAULT_WEIGHTS", "DEGREE", "FrameData",
           "LINEAR_LAWS_FREE", "PARAMETERS", "ZETA_MIN", "coefficients_toml", "get_parameter",
           "provenance_toml", "stroke_phase", "with_parameters"]

DEFAULT_WEIGHTS = {"cl": 1.0, "cd": 1.0, "cm": 4.0}
DEFAULT_PRIOR = 1e-4
# Radau IIA degree of the identification NLP (recorded in the coefficient file).
DEGREE = 3

# Parameter name -> (attribute of OneraCoefficients, index in the law or None, lower, upper).
# Bounds: damping/frequency c0 in [0.02, 3] and c1 in [0, 3] (positive, as the loader
# demands); phase laws e, E_d, E_m in [-5, 5]: wide, they only stop IPOPT wandering.
PARAMETERS = {
    "attached.lambda": ("lam", None, 0.05, 1.0),
    "attached.delta_over_a": ("delta_over_a", None, 0.0, 1.0),
    "lift.a[0]": ("lift_a", 0, 0.02, 3.0), "lift.a[1]": ("lift_a", 1, 0.0, 3.0),
    "lift.sqrt_r[0]": ("lift_sqrt_r", 0, 0.02, 3.0), "lift.sqrt_r[1]": ("lift_sqrt_r", 1, 0.0, 3.0),
    "lift.e[1]": ("lift_e", 1, -5.0, 5.0),
    "drag.a_d[0]": ("drag_a", 0, 0.02, 3.0), "drag.a_d[1]": ("drag_a", 1, 0.0, 3.0),
    "drag.r_d[0]": ("drag_r", 0, 0.02, 3.0), "drag.r_d[1]": ("drag_r", 1, 0.0, 3.0),
    "drag.E_d[1]": ("drag_e", 1, -5.0, 5.0),
    "moment.a_m[0]": ("moment_a", 0, 0.02, 3.0), "moment.a_m[1]": ("moment_a", 1, 0.0, 3.0),
    "moment.r_m[0]": ("moment_r", 0, 0.02, 3.0), "moment.r_m[1]": ("moment_r", 1, 0.0, 3.0),
    "moment.E_m[1]": ("moment_e", 1, -5.0, 5.0),
    # dCz^4 terms: the deep-stall end of each law
    "lift.a[2]": ("lift_a", 2, 0.0, 3.0), "lift.sqrt_r[2]": ("lift_sqrt_r", 2, 0.0, 3.0),
    "lift.e[2]": ("lift_e", 2, -5.0, 5.0),
    "drag.a_d[2]": ("drag_a", 2, 0.0, 3.0), "drag.r_d[2]": ("drag_r", 2, 0.0, 3.0),
    "drag.E_d[2]": ("drag_e", 2, -5.0, 5.0),
    "moment.a_m[2]": ("moment_a", 2, 0.0, 3.0), "moment.r_m[2]": ("moment_r", 2, 0.0, 3.0),
    "moment.E_m[2]": ("moment_e", 2, -5.0, 5.0),
    # lift-coupled drag and moment (onera.py, K_dz, K_mz; 0 in the seed's form): bounds wide,
    # they only stop IPOPT wandering
    "drag.K_dz": ("drag_kz", None, -5.0, 5.0), "moment.K_mz": ("moment_kz", None, -5.0, 5.0),
}
COUPLINGS = ("drag.K_dz", "moment.K_mz")
# Damping pairs (A law, frequency law): at dCz = 0 the stalled parts must not ring, A(0) >=
# 2 ZETA_MIN sqrt(R(0)) (a linear constraint on c0; see docs/theory/dynamic_stall_fit.md).
DAMPING_PAIRS = (("lift.a[0]", "lift.sqrt_r[0]"), ("drag.a_d[0]", "drag.r_d[0]"),
                 ("moment.a_m[0]", "moment.r_m[0]"))
ZETA_MIN = 0.3
# Default free set: every stalled-part law (Petot's forms for lift, drag and moment); the
# attached-flow constants lambda and delta/a stay at the literature values (they are the
# Theodorsen-like lag of attached flow, checked in tests/validation/test_theodorsen.py).
DEFAULT_FREE = tuple(n for n in PARAMETERS if not n.startswith("attached.") and n not in COUPLINGS)
LINEAR_LAWS_FREE = tuple(n for n in DEFAULT_FREE if not n.endswith("[2]"))


# --- data ------------------------------------------------------------------------------------

@dataclass(frozen=True)
class FrameData:
    """One oscillation with measured points: alpha = mean_deg + amplitude_deg sin(k tau) [deg],
    Mach [-]; points[c] = (alpha_deg, value, up) arrays for c in cl, cd, cm (up: upstroke)."""

    label: str
    mach: float
    k: float
    mean_deg: float
    amplitude_deg: float
    points: dict = field(default_factory=dict)

    @property
    def oscillation(self):
        return Oscillation(self.mean_deg, self.amplitude_deg, self.k)

    @classmethod
    def from_mcalister(cls, frame, folder=None, coefficients_=COEFFICIENTS):
        """A McAlister et al. (1982) frame from models/airfoils/mcalister1982_naca0012_*.csv."""
        f = mcalister_frame(frame, folder)
        pts = {}
        for c in coefficients_:
            a, v = mcalister_points(frame, c, folder)
            if a.size:
                pts[c] = (a, v, digitised_upstroke(a))
        if not pts:
            raise InputError(f"McAlister frame {frame}: no digitised points")
        return cls(str(frame), f["mach"], f["k"], f["mean_deg"], f["amplitude_deg"], pts)


def stroke_phase(alpha_deg, up, mean_deg, amplitude_deg):
    """Phase phi in [0, 2 pi) of each point on its own stroke (module docstring) [rad]."""
    if amplitude_deg <= 0:
        raise InputError("identification: a frame needs amplitude > 0")
    s = np.arcsin(np.clip((np.asarray(alpha_deg, float) - mean_deg) / amplitude_deg, -1.0, 1.0))
    return np.mod(np.where(up, s, math.pi - s), 2 * math.pi)


# --- coefficients <-> parameter vector ----------------------------------------------------------

def get_parameter(coeffs: OneraCoefficients, name):
    attr, idx, _, _ = PARAMETERS[name]
    v = getattr(coeffs, attr)
    if idx is None:
        return float(v)
    return float(v.c[idx]) if idx < len(v.c) else 0.0


def with_parameters(coeffs: OneraCoefficients, names, values) -> OneraCoefficients:
    """Copy of ``coeffs`` with the named parameters set to ``values`` (floats or CasADi SX)."""
    changes = {}
    for name, val in zip(names, values):
        if name not in PARAMETERS:
            raise InputError(f"identification: unknown parameter {name!r} (known: {', '.join(PARAMETERS)})")
        attr, idx, _, _ = PARAMETERS[name]
        if idx is None:
            changes[attr] = val
            continue
        law = changes.get(attr, getattr(coeffs, attr))
        c = list(law.c) + [0.0] * (idx + 1 - len(law.c))
        c[idx] = val
        changes[attr] = Law(tuple(c))
    return dataclasses.replace(coeffs, **changes)


# --- coefficient file ---------------------------------------------------------------------------

def _fmt(v):
    return f"{float(v):.6g}"


def _law_list(law: Law):
    c = list(law.c)
    while len(c) > 1 and c[-1] == 0.0:
        c.pop()
    return "[" + ", ".join(_fmt(x) for x in c) + "]"


def provenance_toml(result, header="", source="", extra_provenance=None) -> str:
    """The header comments and the [provenance] tables of an identified coefficient file
    (``result``: an identification.FitResult of any theory family): frames, weights, prior, mesh,
    IPOPT outcome and residuals per frame."""
    pb = result.problem
    lines = [f"# {line}" if line else "#" for line in header.splitlines()]
    lines += ["", "[provenance]", f'source = """{source}"""']
    lines.append(f'theory = "{pb.family.theory_name}"')
    lines.append("frames_fitted = [" + ", ".join(f'"{b.data.label}"' for b in pb.blocks) + "]")
    for k, v in (extra_provenance or {}).items():
        lines.append(f"{k} = {v}")
    lines.append("weights = { " + ", ".join(f"{k} = {_fmt(v)}" for k, v in pb.weights.items()) + " }")
    lines.append(f"prior_weight = {_fmt(pb.prior_weight)}")
    lines.append("free_parameters = [" + ", ".join(f'"{n}"' for n in result.names) + "]")
    lines.append("fitted_values = [" + ", ".join(_fmt(v) for v in result.values) + "]")
    lines.append("std_errors = [" + ", ".join(_fmt(v) for v in result.std_errors) + "]")
    lines.append("start_and_prior = [" + ", ".join(_fmt(v) for v in result.prior) + "]")
    lines.append(f'mesh = "Radau IIA degree {DEGREE}, intervals per frame: '
                 + ", ".join(f"{b.data.label}: {b.n_intervals}" for b in pb.blocks) + '"')
    lines.append(f'ipopt = "{result.status}, {result.iterations} iterations, '
                 f'{result.seconds:.1f} s wall, objective {result.objective:.6g}"')
    lines += ["", "[provenance.residuals]   # model minus data at the fitted frames' points: rms, max |e|"]
    for f, e in result.errors.items():
        lines.append(f'"{f}" = {{ ' + ", ".join(f"{k}_rms = {_fmt(v[0])}, {k}_max = {_fmt(v[1])}"
                                             for k, v in e.items()) + " }")
    return "\n".join(lines)


def coefficients_toml(result, header="", source="", extra_provenance=None) -> str:
    """TOML text of an identified ONERA set (``result``: an identification.FitResult), readable by
    onera.load_onera_coefficients, with its provenance (provenance_toml)."""
    c = result.coefficients
    lines = [provenance_toml(result, header, source, extra_provenance)]
    lines += ["", "[attached]", f"lambda = {_fmt(c.lam)}", f"delta_over_a = {_fmt(c.delta_over_a)}",
              "", "[lift]", f"a = {_law_list(c.lift_a)}", f"sqrt_r = {_law_list(c.lift_sqrt_r)}",
              f"e = {_law_list(c.lift_e)}", f'e_form = "{c.e_form}"',
              "", "[drag]", f"a_d = {_law_list(c.drag_a)}", f"r_d = {_law_list(c.drag_r)}",
              f"E_d = {_law_list(c.drag_e)}"] + ([f"K_dz = {_fmt(c.drag_kz)}"] if c.drag_kz else []) + [
              "", "[moment]", f"a_m = {_law_list(c.moment_a)}", f"r_m = {_law_list(c.moment_r)}",
              f"E_m = {_law_list(c.moment_e)}"] + ([f"K_mz = {_fmt(c.moment_kz)}"] if c.moment_kz else []) + [""]
    return "\n".join(lines)

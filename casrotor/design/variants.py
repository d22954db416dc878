"""A rotor the seed could have tested: the nominal rotor with some unknowns moved
(casrotor.design.assumptions) and the root springs re-identified so that Table 1 still holds.

Re-identification (rigid flap-lag blade on root springs at e_h, uniform mass m [kg/m] from
e_h to the tip, l = 1 - e_h, I_b = m (l R)^3 / 3, Omega [rad/s]):

    nu_beta^2 = K_beta / (I_b Omega^2) + 1 + 3 e_h / (2 l)      -> K_beta  [N m/rad]
    nu_zeta^2 = K_zeta / (I_b Omega^2) +     3 e_h / (2 l)      -> K_zeta  [N m/rad]

with nu_beta = 1.105, nu_zeta = 0.604 /rev (seed Table 1); the same formulas as
scripts/identify_rigid_springs.py. The Lock number gamma = rho a c R^4 / I_b is an unknown of
its own, so m = 3 rho a c R^4 / (gamma (l R)^3) follows from (gamma, e_h). Every elastic
stiffness, spring rate and the polar inertia scale with m (frequencies per rev unchanged); a
moved hinge offset drops the elastic tables (their re-identification is not done here), so an
elastic model of such a variant cannot be built by mistake.

The airfoil-table unknowns (stall angle shift, C_d0, C_l0, C_m0 increments) deform the static
table (TableDeformation) and reach the stall theories through VariantBlade.
"""

from __future__ import annotations

import functools
import hashlib
import math
from dataclasses import dataclass, replace
from types import MappingProxyType

import numpy as np

from casrotor.blade.spec import BladeSpec
from casrotor.design.assumptions import RIGID_STUDY, nominal_values, unknown
from casrotor.errors import InputError

NU_FLAP, NU_LAG = 1.105, 0.604  # seed Table 1, first flap and lag, per rev (theta0 = 0)
# Elastic-table entries that are rates or stiffnesses (scale with m) and inertias (scale with m).
_MASS_SCALED = {"elastic_blade": ("flap_stiffness_Nm2", "lag_stiffness_Nm2", "torsion_stiffness_Nm2",
                                  "polar_inertia_kg_m", "root_flap_spring_Nm_rad", "root_lag_spring_Nm_rad",
                                  "root_torsion_spring_Nm_rad"),
                "modified_model": ("flexure_flap_stiffness_Nm2", "flexure_lag_stiffness_Nm2",
                                   "flexure_torsion_stiffness_Nm2")}


def rigid_springs(mass_kg_m, radius_m, hinge_offset, omega_rad_s, nu_flap=NU_FLAP, nu_lag=NU_LAG):
    """(K_beta, K_zeta) [N m/rad] of the rigid blade with rotating frequencies nu_flap, nu_lag
    [/rev] (module docstring). InputError if a target is below its centrifugal stiffening."""
    l = 1.0 - hinge_offset
    scale = mass_kg_m * (l * radius_m) ** 3 / 3.0 * omega_rad_s ** 2
    cf = 1.5 * hinge_offset / l
    kb, kz = (nu_flap ** 2 - 1.0 - cf) * scale, (nu_lag ** 2 - cf) * scale
    if kb < 0 or kz < 0:
        raise InputError(f"hinge offset {hinge_offset}: Table 1 frequencies are below the centrifugal "
                         f"stiffening (K_beta {kb:.3g}, K_zeta {kz:.3g} N m/rad)")
    return kb, kz


def mass_for_lock(rotor, lock_number, hinge_offset):
    """Mass per length [kg/m] giving ``lock_number`` at ``hinge_offset`` on ``rotor``'s air,
    chord, radius and lift slope."""
    g, l_r = rotor.geometry, (1.0 - hinge_offset) * rotor.geometry.radius_m
    return (3.0 * rotor.environment.air_density_kg_m3 * rotor.airfoil.lift_curve_slope_per_rad
            * g.chord_m * g.radius_m ** 4 / (lock_number * l_r ** 3))


def _scaled_extra(rotor, ratio, keep_elastic):
    extra = {k: dict(v) if isinstance(v, (dict, MappingProxyType)) else v for k, v in rotor.extra.items()}
    if not keep_elastic:
        for table in _MASS_SCALED:
            extra.pop(table, None)
        return MappingProxyType(extra)
    for table, keys in _MASS_SCALED.items():
        for key in keys:
            if table in extra and key in extra[table]:
                extra[table][key] = extra[table][key] * ratio
    return MappingProxyType(extra)


@dataclass(frozen=True)
class TableDeformation:
    """A deformation of a static airfoil table standing for its low-Reynolds-number unknowns.

    stall_shift_deg: both stall breaks move outward by this [deg] (negative: inward); the
    attached part is kept. With per side s = +1 (alpha > 0), -1 (alpha < 0) a weight w_s(alpha)
    that is 0 near zero lift, 1 over the stall region and 0 beyond 30 deg,

        psi(alpha) = alpha - s D w_s(alpha),   cl'(alpha) = cl(psi) + s D w_s(alpha) k_s,
        cd'(alpha) = cd(psi),  cm'(alpha) = cm(psi),

    k_s the table's secant slope over the weight's ramp, so a straight attached segment is
    unchanged exactly and the stall break with C_l,max moves by D (and k_s D). dcd, dcl, dcm:
    increments of drag, lift and moment over forward flow (weight 1 for |alpha| <= 20 deg,
    cosine to 0 at 30 deg), the table's C_d0, C_l0, C_m0 unknowns."""

    stall_shift_deg: float = 0.0
    dcd: float = 0.0
    dcl: float = 0.0
    dcm: float = 0.0

    # (ramp start, ramp full) [deg] of the positive and negative stall side: the tables'
    # attached segments (naca23012 at Re 2e5: straight 4-10 deg and -2..-6 deg).
    RAMPS = {1: (4.0, 10.0), -1: (2.0, 6.0)}

    @property
    def identity(self) -> bool:
        return self.stall_shift_deg == 0.0 and self.dcd == 0.0 and self.dcl == 0.0 and self.dcm == 0.0

    @staticmethod
    def _ramp(x, zero, full):
        t = np.clip((x - zero) / (full - zero), 0.0, 1.0)
        return 0.5 * (1.0 - np.cos(np.pi * t))

    def _side_weight(self, a, s):
        r0, r1 = self.RAMPS[s]
        x = s * a
        return np.where(x > 0, self._ramp(x, r0, r1) * (1.0 - self._ramp(x, 20.0, 30.0)), 0.0)

    def apply(self, table):
        """The deformed AirfoilTable (same angles; header notes the deformation)."""
        a = table.alpha_deg
        cl, cd, cm = table.cl.copy(), table.cd.copy(), table.cm.copy()
        if self.stall_shift_deg:
            shift = np.zeros_like(a)
            lift = np.zeros_like(a)
            for s in (1, -1):
                r0, r1 = self.RAMPS[s]
                k = (np.interp(s * r1, a, table.cl) - np.interp(s * r0, a, table.cl)) / (s * (r1 - r0))
                w = self._side_weight(a, s)
                shift += s * self.stall_shift_deg * w
                lift += s * self.stall_shift_deg * w * k
            psi = a - shift
            cl = np.interp(psi, a, table.cl) + lift
            cd = np.interp(psi, a, table.cd)
            cm = np.interp(psi, a, table.cm)
        fwd = 1.0 - self._ramp(np.abs(a), 20.0, 30.0)
        cl, cd, cm = cl + self.dcl * fwd, np.maximum(cd + self.dcd * fwd, 0.0), cm + self.dcm * fwd
        note = (f"deformed by casrotor.design.variants.TableDeformation(stall_shift_deg={self.stall_shift_deg:g}, "
                f"dcd={self.dcd:g}, dcl={self.dcl:g}, dcm={self.dcm:g})")
        # the name becomes CasADi function names (letters, digits, single underscores only)
        tag = hashlib.sha1(repr((self.stall_shift_deg, self.dcd, self.dcl, self.dcm)).encode()).hexdigest()[:10]
        return replace(table, name=f"{table.name}_deformed{tag}", cl=cl, cd=cd, cm=cm,
                       header=tuple(table.header) + (note,))


@functools.lru_cache(maxsize=64)
def deformed_airfoil(name: str, deformation: TableDeformation):
    """The smooth (spline-fitted) deformed table of airfoil ``name`` (cached per process)."""
    from casrotor.aero.airfoil import load_airfoil_table
    from casrotor.aero.quasisteady import smooth_airfoil
    from casrotor.aero.smooth import SmoothAirfoil
    if deformation.identity:
        return smooth_airfoil(name)
    return SmoothAirfoil.from_table(deformation.apply(load_airfoil_table(name)))


@dataclass(frozen=True)
class VariantBlade(BladeSpec):
    """A BladeSpec whose stall theories read a deformed static table (and, for dynamic stall,
    an ONERA coefficient set by name); linear theory is unchanged (its C_d0, C_l0, C_m0 are the
    variant rotor's own)."""

    deformation: TableDeformation = TableDeformation()
    onera_set: str | None = None

    def make_theory(self, rotor):
        from casrotor.aero.quasisteady import QuasisteadyStall, linear_coefficients_for
        if self.aero == "linear":
            return super().make_theory(rotor)
        af = deformed_airfoil(rotor.airfoil.name, self.deformation)
        if self.aero == "quasisteady":
            return QuasisteadyStall.create(linear_coefficients_for(rotor), af, cl0=rotor.airfoil.cl0)
        if self.aero == "dynamic-stall":
            from casrotor.aero.onera import OneraDynamicStall
            return OneraDynamicStall.create(linear_coefficients_for(rotor), af, cl0=rotor.airfoil.cl0,
                                            coefficients=self.onera_set or rotor.airfoil.name)
        raise InputError(f"variant tables are not wired into {self.aero!r}")


@dataclass(frozen=True)
class Variant:
    """A variant rotor with its table deformation and ONERA set (what a blade spec needs)."""

    rotor: object
    deformation: TableDeformation
    onera_set: str | None
    values: tuple  # ((name, value), ...) as asked
    # worst relative change of the elastic models' Table 1 frequencies caused by a moved polar
    # radius of gyration (casrotor.design.flexure_variants.with_polar_gyration); 0 otherwise
    frequency_change: float = 0.0

    def blade(self, structure: str, aero: str, **kw) -> VariantBlade:
        return VariantBlade(structure, aero, deformation=self.deformation, onera_set=self.onera_set, **kw)


def make_variant(rotor, values: dict) -> Variant:
    """The nominal ``rotor`` with the unknowns ``values`` ({name: value}, names from
    RIGID_STUDY, onera_set or polar_gyration_per_chord; missing ones stay nominal) and its
    springs re-identified.

    polar_gyration_per_chord k_m sets the elastic models' I_p = m (k_m c)^2 with GJ, K_phi and
    the flexure GJ scaled with it (casrotor.design.flexure_variants.with_polar_gyration, which
    keeps the torsion frequencies of the spring model; the remaining change of the Table 1
    frequencies is Variant.frequency_change); it needs the elastic tables, so it cannot be
    combined with a moved hinge offset."""
    nominal = nominal_values(rotor)
    v = dict(nominal)
    for name, value in values.items():
        u = unknown(name)
        if name not in RIGID_STUDY + ("onera_set", "polar_gyration_per_chord") and value != nominal[name]:
            raise InputError(f"{name}: moving it needs the elastic re-identification (not supported here)")
        v[name] = value if u.discrete else float(value)
    e = v["hinge_offset"]
    mass = mass_for_lock(rotor, v["lock_number"], e)
    kb, kz = rigid_springs(mass, rotor.geometry.radius_m, e, rotor.rotor_speed_rad_s)
    keep_elastic = math.isclose(e, rotor.geometry.hinge_offset, rel_tol=0.0, abs_tol=1e-15)
    new = replace(rotor, name=f"{rotor.name}~variant",
                  geometry=replace(rotor.geometry, hinge_offset=e),
                  blade=replace(rotor.blade, mass_per_length_kg_m=mass),
                  springs=replace(rotor.springs, flap_Nm_rad=kb, lag_Nm_rad=kz,
                                  lag_damping_ratio=v["lag_damping_ratio"], hinge_sequence=v["hinge_sequence"]),
                  airfoil=replace(rotor.airfoil, cd0=v["cd0"], cl0=v["cl0"], cm0=v["cm0"]),
                  extra=_scaled_extra(rotor, mass / rotor.blade.mass_per_length_kg_m, keep_elastic))
    deformation = TableDeformation(v["stall_angle_shift_deg"], v["cd0"] - nominal["cd0"],
                                   v["cl0"] - nominal["cl0"], v["cm0"] - nominal["cm0"])
    onera = None if v["onera_set"] == nominal["onera_set"] else v["onera_set"]
    change = 0.0
    if v["polar_gyration_per_chord"] != nominal["polar_gyration_per_chord"]:
        if not keep_elastic:
            raise InputError("polar_gyration_per_chord needs the elastic tables, which a moved hinge offset drops")
        from casrotor.design.flexure_variants import with_polar_gyration
        new, change = with_polar_gyration(new, v["polar_gyration_per_chord"])
        new = replace(new, name=f"{rotor.name}~variant")
    return Variant(new, deformation, onera, tuple(sorted((k, values[k]) for k in values)), change)


def rigid_frequencies(rotor) -> tuple:
    """(flap, lag) rotating uncoupled frequencies [/rev] of the rigid blade of ``rotor`` at
    theta = 0, from the model's own linearised energies (casrotor.structure.frequencies), an
    independent check of the re-identification formulas."""
    from casrotor.structure.frequencies import uncoupled_frequencies, vacuum_matrices
    from casrotor.structure.registry import make_structure
    f = uncoupled_frequencies(vacuum_matrices(make_structure("rigid-flap-lag", rotor)))
    return f["flap"][0], f["lag"][0]

"""The point functions of whichever casrotor a worker imported, called one way.

A ``--tree`` checkout has one of two layouts: this one (``casrotor.blade``: a frozen BladeSpec
carries structure, aero and options) or the flat one before the issue-12 restructure
(``casrotor.stability`` with structure and aero as strings plus ``**structure_options``,
``casrotor.choices`` for the default meshes). :class:`TreeAPI` hides the difference, so the
benchmark and the method study time old and new trees with the same worker code.

Imported by worker processes (see casrotor.bench.harness): casrotor only inside methods.
"""

from __future__ import annotations

import dataclasses
import importlib


class TreeAPI:
    """blade_model / periodic_problem / stability_point / methods of the imported casrotor."""

    def __init__(self, spanwise: str = "seed"):
        self.spanwise = spanwise
        try:
            from casrotor.blade import point, stability
            from casrotor.blade.spec import BladeSpec
            from casrotor.rotor.operating import OperatingPoint
            self._spec = BladeSpec
            self._model, self._problem = point.blade_model, point.periodic_problem
            self._point = stability.stability_point
        except ImportError:  # the flat layout (commit a2b46de and before)
            old = importlib.import_module("casrotor.stability")
            OperatingPoint = importlib.import_module("casrotor.operating").OperatingPoint
            self._spec = None
            self._model, self._problem, self._point = old.blade_model, old.periodic_problem, old.stability_point
        from casrotor.periodic.collocation import Collocation
        from casrotor.periodic.shooting import Shooting
        self.OperatingPoint, self._collocation, self.Shooting = OperatingPoint, Collocation, Shooting

    def blade_model(self, rotor, structure, aero, **options):
        """The blade model; ``options`` (mesh, n_modes, ...) as BladeSpec fields."""
        if self._spec is None:
            if self.spanwise != "seed":
                raise RuntimeError("the flat layout has only the seed spanwise mesh")
            return self._model(rotor, structure, aero, **options)
        return self._model(rotor, self._blade(structure, aero, **options))

    def _blade(self, structure, aero, **options):
        """The BladeSpec of a case. With ``spanwise="seed"`` the spanwise mesh is pinned to the
        seed's five midpoint stations (the flat layout's only default) unless given, so that
        every tree solves the same problem and timings and damping compare across trees; with
        ``spanwise="default"`` it is the tree's default for the theory (BladeSpec's own)."""
        from casrotor.blade.model import SpanwiseMesh
        pinned = {"mesh": SpanwiseMesh(5, 1)} if self.spanwise == "seed" else {}
        return self._spec(structure, aero, **(pinned | options))

    def periodic_problem(self, model, op):
        return self._problem(model, op)

    def stability_point(self, rotor, op, structure, aero, method, guess=None):
        if self._spec is None:
            return self._point(rotor, op, structure, aero, method=method, guess=guess)
        return self._point(rotor, op, self._blade(structure, aero), method=method, guess=guess)

    def collocation(self, jit: bool = False, condensed: bool = False, **settings):
        """Collocation(**settings) with ``jit`` and ``condensed`` passed explicitly wherever the
        tree's Collocation has the field (trees of this layout default jit to False and choose
        the condensed form per problem by default; older ones read CASROTOR_JIT, which the
        harness removes from the worker's environment; the oldest have neither)."""
        fields = {f.name for f in dataclasses.fields(self._collocation)}
        for name, value in (("jit", jit), ("condensed", condensed)):
            if name in fields:
                settings[name] = value
            elif value:
                raise RuntimeError(f"this tree's Collocation has no {name} option")
        return self._collocation(**settings)

    @staticmethod
    def point_functions(method, problem):
        """Build (and for jit, compile) the collocation point functions: public
        ``point_functions`` in this layout, ``_point_functions`` in the flat one."""
        build = getattr(method, "point_functions", None) or getattr(method, "_point_functions")
        return build(problem)

    @staticmethod
    def default_intervals(aero: str) -> int:
        """The tree's default collocation mesh for ``aero`` (40 in trees older than the
        per-theory defaults)."""
        for module in ("casrotor.blade.defaults", "casrotor.choices"):
            try:
                return importlib.import_module(module).default_intervals(aero)
            except (ImportError, AttributeError):
                continue
        return 40

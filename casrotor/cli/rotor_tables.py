"""The rotor file's structural tables, checked when the command is read: ``[elastic_blade]``
(the elastic blade models) and ``[modified_model]`` (the modified flap-lag-torsion model) are
pass-through tables of the loader (casrotor.rotor.loader.PASS_THROUGH_TABLES), validated by
casrotor.structure.elastic_params only when a model is built, the first step of the solve.
Reading them here refuses a bad field before any solve starts, with the same one-line message
(InputError, exit 2)."""

from __future__ import annotations

# The tables each structure reads (casrotor.structure.registry.make_structure).
TABLES = {"flap-lag": ("elastic_blade",), "flap-lag-torsion": ("elastic_blade",),
          "modified-flap-lag-torsion": ("elastic_blade", "modified_model")}


def check_structure_tables(rotor, structure: str | None) -> None:
    """InputError naming the field when a table that ``structure`` reads is missing or bad;
    nothing for the rigid blade (or no structure)."""
    from casrotor.structure.elastic_params import elastic_blade_properties, modified_model_properties
    readers = {"elastic_blade": elastic_blade_properties, "modified_model": modified_model_properties}
    for table in TABLES.get(structure, ()):
        readers[table](rotor)

"""Glove files (YAML): the palm material per axis as a Kelvin element, and a glove mass.

Same unit vocabulary and validation as model and tool files (docs/glove-spec.md).
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path
from typing import Any

from handarm_cli.inputs.checks import AnyPositive, Magnitude
from handarm_cli.inputs.ids import id_schema, load_unique
from handarm_cli.inputs.schema_parts import NONNEGATIVE, axes_schema, units_schema
from handarm_cli.inputs.units import si_factor
from handarm_cli.inputs.validate import FileKind, validate
from handarm_cli.inputs.yamlio import LocatedDocument, read_yaml
from handarm_cli.mechanics.glove import Glove, GloveAxis
from handarm_cli.mechanics.model import AXES

_QUANTITIES = ("mass", "stiffness", "damping")

_AXIS = {
    "type": "object",
    "required": ["stiffness", "damping"],
    "additionalProperties": False,
    "properties": {
        "stiffness": {**NONNEGATIVE, "description": "palm material stiffness (units.stiffness)"},
        "damping": {**NONNEGATIVE, "description": "palm material damping (units.damping)"},
        "mass": {**NONNEGATIVE, "default": 0, "description": "glove mass moving with the palm"},
    },
}

GLOVE_SCHEMA: dict[str, Any] = {
    "$schema": "https://json-schema.org/draft/2020-12/schema",
    "title": "handarm glove file",
    "description": "A glove between handle and hand (docs/glove-spec.md).",
    "type": "object",
    "required": ["id", "units", "axes"],
    "additionalProperties": False,
    "properties": {
        "id": id_schema("the glove's id"),
        "name": {"type": "string", "maxLength": 500},
        "notes": {"type": "array", "items": {"type": "string"}},
        "units": units_schema(_QUANTITIES, required=("stiffness", "damping")),
        "axes": axes_schema(_AXIS),
    },
}

GLOVE = FileKind(
    "glove",
    "a glove for the coupled analysis and ISO 10819-style screening (docs/glove-spec.md)",
    lambda: GLOVE_SCHEMA,
    checks=(
        AnyPositive(("axes", "*"), ("stiffness", "damping"), (0.0, 0.0)),
        Magnitude(("axes",), "model_number_magnitude"),
    ),
    key_nouns={("axes", "*"): "axis"},
    value_nouns={("units", "*"): "{key} unit"},
    hints={(): "with keys id, units, axes", ("id",): "lowercase letters, digits, '.', '_', '-'"},
)


def build_glove(doc: LocatedDocument) -> Glove:
    """Validate a parsed glove file and build the SI :class:`Glove`."""
    validate(doc, GLOVE)
    data = doc.data
    units = data["units"]
    if any(a.get("mass", 0) for a in data["axes"].values()) and "mass" not in units:
        raise doc.error(("units",), "missing unit for 'mass' (a glove mass is given)")
    f = {q: si_factor(q, units[q]) for q in _QUANTITIES if q in units}
    axes = tuple(
        GloveAxis(
            axis=a,
            stiffness=float(data["axes"][a]["stiffness"]) * f["stiffness"],
            damping=float(data["axes"][a]["damping"]) * f["damping"],
            mass=float(data["axes"][a].get("mass", 0.0)) * f.get("mass", 1.0),
        )
        for a in AXES
        if a in data["axes"]
    )
    return Glove(
        id=data["id"],
        name=str(data.get("name", data["id"])),
        axes=axes,
        notes=tuple(data.get("notes", ())),
        file=doc.file,
    )


def load_glove(path: str | Path) -> Glove:
    """Read, validate and convert a glove file (YAML)."""
    return build_glove(read_yaml(path))


def load_gloves(paths: Iterable[str | Path]) -> tuple[Glove, ...]:
    """Load glove files in order; the same id in two files (or ``none``) is an error."""
    return load_unique(paths, load_glove, "glove", {"none": "the bare hand"})

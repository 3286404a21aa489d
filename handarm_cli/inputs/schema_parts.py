"""JSON Schema parts shared by the file kinds with a ``units:`` block and per-axis entries
(model, tool, glove and reference files)."""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from handarm_cli.inputs.units import accepted
from handarm_cli.mechanics.model import AXES

#: A positive number, a non-negative one.
POSITIVE: dict[str, Any] = {"type": "number", "exclusiveMinimum": 0}
NONNEGATIVE: dict[str, Any] = {"type": "number", "minimum": 0}


def units_schema(quantities: Iterable[str], required: Iterable[str] = ()) -> dict[str, Any]:
    """A ``units:`` block: each quantity's accepted unit names (docs/model-spec.md)."""
    out: dict[str, Any] = {"type": "object"}
    if need := list(required):
        out["required"] = need
    out["additionalProperties"] = False
    out["properties"] = {q: {"enum": accepted(q)} for q in quantities}
    return out


def axes_schema(axis: dict[str, Any]) -> dict[str, Any]:
    """An ``axes:`` mapping of at least one of x_h, y_h, z_h, each an ``axis`` entry."""
    return {
        "type": "object",
        "minProperties": 1,
        "additionalProperties": False,
        "properties": {a: axis for a in AXES},
    }

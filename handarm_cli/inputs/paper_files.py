"""The paper's data as transcribed: Table 2 (with Table 1 misprint hypotheses) and verdicts.

Both are validated by their schema (:data:`TABLE2`, :data:`VERDICTS`); nothing in them feeds
a computation, they are set beside handarm's results.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from handarm_cli.inputs.schema_parts import NONNEGATIVE
from handarm_cli.inputs.validate import FileKind, Pattern, published, validate
from handarm_cli.inputs.yamlio import read_yaml
from handarm_cli.mechanics.model import AXES


@dataclass(frozen=True)
class MisprintHypothesis:
    """One Table 1 value to try instead of the printed one (in the model file's units)."""

    model: str
    axis: str
    key: str
    index: int
    value: float
    note: str


_MODES = {
    "natural_frequencies_Hz": {"type": "array", "items": NONNEGATIVE},
    "damping_ratios": {
        "title": "a list of damping ratios, or a word (e.g. 'Distributed')",
        "anyOf": [{"type": "array", "items": NONNEGATIVE}, {"type": "string"}],
    },
}
_STAGE_ENTRY = {"type": "object", "additionalProperties": False, "properties": _MODES}
_TABLE2_ENTRY = {
    "type": "object",
    "additionalProperties": False,
    "properties": {
        **_MODES,
        "deflection_mm": NONNEGATIVE,
        "deflection_basis": {
            "enum": ["whole model", "skeleton held"],
            "default": "whole model",
            "description": "what the paper's deflection is of: the whole model, or the "
            "coupling at the handle with the skeleton held (Wood et al., Section 3.2); the "
            "comparison takes handarm's reading of the same",
        },
        "stages": {"type": "object", "additionalProperties": _STAGE_ENTRY},
    },
}


def _per_axis(entry: dict[str, Any]) -> dict[str, Any]:
    return {
        "type": "object",
        "title": "a mapping of axis (xh, yh, zh) -> entry",
        "additionalProperties": False,
        "properties": {axis: entry for axis in AXES},
    }


_HYPOTHESIS = {
    "type": "object",
    "required": ["model", "axis", "key", "index", "value", "note"],
    "additionalProperties": False,
    "properties": {
        "model": {"type": "string"},
        "axis": {"enum": list(AXES)},
        "key": {"type": "string", "description": "a list key of the model's axis"},
        "index": {"type": "integer", "minimum": 0},
        "value": {"type": "number", "description": "in the model file's units"},
        "note": {"type": "string"},
    },
}


def _table2_schema() -> dict[str, Any]:
    return published(
        "handarm transcription of Table 2",
        "Rakheja et al. (2002) Table 2 as printed: natural frequencies (Hz), damping ratios "
        "and static deflection (mm) per model and axis, and Table 1 misprint hypotheses "
        "(configs/paper/table2.yaml).",
        {
            "type": "object",
            "required": ["models"],
            "additionalProperties": False,
            "properties": {
                "source": {"type": "string"},
                "feed_force_N": NONNEGATIVE,
                "models": {
                    "type": "object",
                    "title": "a mapping of model id -> axis -> entries",
                    "additionalProperties": _per_axis(_TABLE2_ENTRY),
                },
                "misprint_hypotheses": {"type": "array", "items": _HYPOTHESIS},
            },
        },
    )


_VERDICT: dict[str, Any] = {
    "type": "object",
    "additionalProperties": False,
    "properties": {
        "dpmi": {"enum": ["within", "partly", "outside"]},
        "deflection": {"enum": ["acceptable", "excessive", "not computed"]},
        "suitable": {"type": "boolean"},
        "stability": {
            "enum": ["unstable"],
            "description": "the paper calls the model unstable (Section 3.2: positive "
            "eigenvalues); absent where it does not; the report checks the claim",
        },
        "text": {"type": "string"},
    },
}


def _verdicts_schema() -> dict[str, Any]:
    return published(
        "handarm transcription of the paper's verdicts",
        "The paper's conclusions per model and axis (Sections 3.1-3.3 and 4): DPMI against "
        "the ISO 10068 range, deflection, overall suitability (configs/paper/verdicts.yaml).",
        {
            "type": "object",
            "required": ["models"],
            "additionalProperties": False,
            "properties": {
                "source": {"type": "string"},
                "models": {
                    "type": "object",
                    "title": "a mapping of model id -> axis -> verdict",
                    "additionalProperties": _per_axis(_VERDICT),
                },
            },
        },
    )


_AXIS_KEYS: dict[Pattern, str] = {("models", "*", "*"): "axis"}
TABLE2 = FileKind(
    "table2",
    "the paper's Table 2 as transcribed (configs/paper/table2.yaml)",
    _table2_schema,
    key_nouns=_AXIS_KEYS,
    value_nouns={("misprint_hypotheses", "*", "axis"): "axis"},
)
VERDICTS = FileKind(
    "verdicts",
    "the paper's verdicts per model and axis (configs/paper/verdicts.yaml)",
    _verdicts_schema,
    key_nouns=_AXIS_KEYS,
)


def load_table2(path: str | Path) -> dict:
    """Read ``configs/paper/table2.yaml`` (checked for shape; the values are the paper's).

    ``misprint_hypotheses`` entries become :class:`MisprintHypothesis` objects under the key
    ``"hypotheses"``.
    """
    doc = read_yaml(path)
    validate(doc, TABLE2)
    hyps = [
        MisprintHypothesis(
            h["model"], h["axis"], h["key"], int(h["index"]), float(h["value"]), h["note"]
        )
        for h in doc.data.get("misprint_hypotheses") or []
    ]
    return {**doc.data, "hypotheses": hyps}


def load_verdicts(path: str | Path) -> dict:
    """Read ``configs/paper/verdicts.yaml``: model id -> axis -> the paper's verdict."""
    doc = read_yaml(path)
    validate(doc, VERDICTS)
    return doc.data

"""Model spec files (YAML): validation with located errors, conversion to SI models.

The spec layer is the only place that sees raw dictionaries; it returns immutable
:class:`~handarm_cli.mechanics.model.HandArmModel` objects in SI units. The format is
documented in ``docs/model-spec.md``; its JSON Schema (:func:`json_schema`, what ``handarm
schema`` prints) is in :mod:`handarm_cli.inputs.model_schema`, the builders per structure in
:mod:`handarm_cli.inputs.model_build`.
"""

from __future__ import annotations

from collections.abc import Iterable
from pathlib import Path

from handarm_cli.inputs.ids import load_unique
from handarm_cli.inputs.model_build import Units, axis_mechanics
from handarm_cli.inputs.model_schema import MODEL, json_schema
from handarm_cli.inputs.validate import validate
from handarm_cli.inputs.yamlio import KeyPath, LocatedDocument, read_yaml
from handarm_cli.mechanics.model import AXES, AxisModel, HandArmModel, Study

__all__ = ["build_model", "json_schema", "load_model", "load_models", "validate_spec"]


def validate_spec(doc: LocatedDocument) -> None:
    """Check a parsed model spec against :data:`MODEL`; raise :class:`SpecError` on the first
    fault (file, line, key path, what is wrong)."""
    validate(doc, MODEL)


def _study(data: dict) -> Study:
    st = data.get("study") or {}
    gf = st.get("grip_force_N")
    grip = () if gf is None else tuple(float(x) for x in (gf if isinstance(gf, list) else [gf]))
    fr = st.get("frequency_range_Hz")
    return Study(
        grip_force_n=grip,
        grip_force_note=st.get("grip_force_note", ""),
        frequency_range_hz=(float(fr[0]), float(fr[1])) if fr else None,
        excitation=st.get("excitation", ""),
    )


def build_model(doc: LocatedDocument) -> HandArmModel:
    """Validate a parsed spec and build the SI :class:`HandArmModel`.

    Parameters
    ----------
    doc : LocatedDocument
        A parsed model spec (:func:`handarm_cli.inputs.yamlio.read_yaml`).

    Raises
    ------
    SpecError
        With file, line, key path and the problem, for any invalid input.
    """
    validate_spec(doc)
    data = doc.data
    u = Units(doc)
    model_assumptions = tuple(data.get("assumptions", ()))
    axes: dict[str, AxisModel] = {}
    for axis in AXES:  # in ISO 8727 order, whatever the file's order
        if axis not in data["axes"]:
            continue
        spec = data["axes"][axis]
        path: KeyPath = ("axes", axis)
        mech, table, auto = axis_mechanics(doc, u, spec, path)
        axes[axis] = AxisModel(
            axis=axis,
            structure=spec["structure"],
            mechanics=mech,
            assumptions=model_assumptions + tuple(spec.get("assumptions", ())) + auto,
            notes=tuple(spec.get("notes", ())),
            parameters=table,
        )
    return HandArmModel(
        id=data["id"],
        name=data.get("name", data["id"]),
        short_name=data.get("short_name", ""),
        source=data.get("source", ""),
        reference=data.get("reference", ""),
        axes=axes,
        study=_study(data),
        assumptions=model_assumptions,
        notes=tuple(data.get("notes", ())),
        file=doc.file,
        units=dict(data.get("units", {})),
    )


def load_model(path: str | Path) -> HandArmModel:
    """Read, validate and convert a model spec file (YAML) to an SI :class:`HandArmModel`.

    Parameters
    ----------
    path : str or Path
        The model file.

    Raises
    ------
    SpecError
        With file, line, key path and the problem, for any invalid input.
    """
    return build_model(read_yaml(path))


def load_models(paths: Iterable[str | Path]) -> tuple[HandArmModel, ...]:
    """Load model files in order; the same id in two files is an error.

    Parameters
    ----------
    paths : iterable of str or Path
        Model spec files.
    """
    return load_unique(paths, load_model, "model")

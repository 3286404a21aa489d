"""One way to validate an input file: its JSON Schema, then a few explicit checks.

Every file kind (model spec, evaluation / sweep / fit config, reference envelope, the paper's
Table 2 and verdicts, measured DPMI) is a :class:`FileKind`: a JSON Schema (draft 2020-12)
and the handful of rules JSON Schema cannot say (:mod:`handarm_cli.inputs.checks`:
:class:`Increasing`, :class:`Ordered`,
:class:`Bounds`, :class:`SameLength`, :class:`OneOf`, :class:`Unique`, :class:`AnyPositive`).
:func:`validate` checks a :class:`~handarm_cli.inputs.yamlio.LocatedDocument` in three steps,
each reporting its first fault as one :class:`~handarm_cli.errors.SpecError` line
``file:line: key.path: message``:

1. the schema: of all violations the most telling one is reported (an unknown key before the
   required key it was probably meant to be, so ``dampng:`` reads ``unknown key 'dampng' (did
   you mean 'damping'?)`` and not "missing required key 'damping'");
2. finiteness: NaN and infinity are refused everywhere (JSON Schema has no such keyword);
3. the explicit checks, in the order the kind lists them.

CSV tables are validated the same way once read into a located document whose lines are the
CSV lines (:mod:`handarm_cli.inputs.csv_tables`). The registry of kinds, for ``handarm
schema``, is :mod:`handarm_cli.inputs.kinds`.
"""

from __future__ import annotations

import difflib
import functools
import math
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any, cast

import jsonschema

from handarm_cli.formatting import human
from handarm_cli.inputs.checks import (  # noqa: F401  (the kinds import the checks from here)
    AnyPositive,
    AtMost,
    Bounds,
    Check,
    Increasing,
    Magnitude,
    OneOf,
    Ordered,
    Pattern,
    Problem,
    Reserved,
    SameLength,
    Unique,
    matches,
    nodes,
    show,
)
from handarm_cli.inputs.yamlio import KeyPath, LocatedDocument

SCHEMA_DIALECT = "https://json-schema.org/draft/2020-12/schema"

# ---------------------------------------------------------------------------------------------
# Paths and words
# ---------------------------------------------------------------------------------------------


def _lookup(table: Mapping[Pattern, str], path: KeyPath) -> str | None:
    for pattern, value in table.items():
        if matches(pattern, path):
            return value
    return None


# Units named by the suffix of a key (the house style puts units in key names).
_UNIT_SUFFIXES = (
    ("_Ns_per_m_per_N", "N s/m/N"),
    ("_N_per_m_per_N", "N/m/N"),
    ("_Ns_per_m", "N s/m"),
    ("_N_per_m", "N/m"),
    ("_Hz", "Hz"),
    ("_mm", "mm"),
    ("_kg", "kg"),
    ("_deg", "deg"),
    ("_g", "g"),
    ("_N", "N"),
)


def _unit(path: KeyPath) -> str:
    key = next((p for p in reversed(path) if isinstance(p, str)), "")
    return next((f" {unit}" for suffix, unit in _UNIT_SUFFIXES if key.endswith(suffix)), "")


def _names(values: Any) -> str:
    return ", ".join(str(v) for v in values)


def nearest(word: Any, allowed: list[str]) -> str | None:
    """The allowed word closest to a misspelt one, or None when none is close."""
    hits = difflib.get_close_matches(str(word), [str(a) for a in allowed], n=1, cutoff=0.6)
    return hits[0] if hits else None


_TYPE_WORDS = {
    "object": "a mapping",
    "array": "a list",
    "number": "a number",
    "integer": "a whole number",
    "string": "a string",
    "boolean": "true or false",
    "null": "null",
}


def _expected(schema: Any) -> str:
    """What a schema expects, in words (for type mismatches)."""
    if not isinstance(schema, dict):
        return "a value"
    if "title" in schema:
        return schema["title"]
    if "const" in schema:
        return show(schema["const"])
    if "enum" in schema:
        return "one of " + _names(schema["enum"])
    if "anyOf" in schema:
        return " or ".join(_expected(s) for s in schema["anyOf"])
    t = schema.get("type")
    if isinstance(t, list):
        return " or ".join(_TYPE_WORDS.get(x, str(x)) for x in t)
    return _TYPE_WORDS.get(t, "a value") if t else "a value"


# ---------------------------------------------------------------------------------------------
# File kinds
# ---------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class FileKind:
    """One kind of input file: its schema, its explicit checks and the words for its keys.

    Attributes
    ----------
    name : str
        The name ``handarm schema NAME`` knows it by, e.g. ``"evaluate"``.
    summary : str
        One line for ``handarm schema --list``.
    schema : callable
        Returns the complete JSON Schema document (draft 2020-12), as published.
    checks : tuple
        Rules beyond the schema, run in this order after it.
    key_nouns : mapping
        Pattern -> what the keys there are called (``"axis"``, ``"column"``), for
        "unknown axis 'xx'" rather than "unknown key 'xx'".
    value_nouns : mapping
        Pattern -> what an enumerated value there is (``"axis"``, ``"{key} unit"`` with the
        key's name filled in), for "unknown axis 'xx' (valid: xh, yh, zh)".
    hints : mapping
        Pattern -> a phrase appended to value errors there, e.g. what an id may contain.
    """

    name: str
    summary: str
    schema: Callable[[], dict[str, Any]]
    checks: tuple[Check, ...] = ()
    key_nouns: Mapping[Pattern, str] = field(default_factory=dict)
    value_nouns: Mapping[Pattern, str] = field(default_factory=dict)
    hints: Mapping[Pattern, str] = field(default_factory=dict)

    @functools.cached_property
    def validator(self) -> jsonschema.Draft202012Validator:
        """The compiled validator (built once per kind)."""
        return Validator(self.schema())


@functools.lru_cache(maxsize=256)
def ecma_regex(pattern: str) -> re.Pattern[str]:
    """A JSON Schema ``pattern`` compiled with ECMA-262's meaning of ``$``: the end of the text.

    Python's ``$`` also matches before a final newline, so ``^[a-z]+$`` would take ``"t1\\n"``
    (and name a file with a newline). Each ``$`` outside a character class becomes
    ``(?![\\s\\S])``; the rest of the pattern is read as Python reads it.
    """
    out, i, in_class = [], 0, False
    while i < len(pattern):
        c = pattern[i]
        if c == "\\":
            out.append(pattern[i : i + 2])
            i += 2
            continue
        if in_class:
            in_class = c != "]"
        elif c == "[":
            in_class = True
        elif c == "$":
            c = r"(?![\s\S])"
        out.append(c)
        i += 1
    return re.compile("".join(out))


def _pattern(validator: Any, pattern: str, instance: Any, schema: dict[str, Any]) -> Any:
    if validator.is_type(instance, "string") and not ecma_regex(pattern).search(instance):
        yield jsonschema.ValidationError(f"{instance!r} does not match {pattern!r}")


#: Draft 2020-12 with ``pattern`` read as ECMA-262 reads it (:func:`ecma_regex`).
Validator = jsonschema.validators.extend(jsonschema.Draft202012Validator, {"pattern": _pattern})


def published(title: str, description: str, body: dict[str, Any]) -> dict[str, Any]:
    """A complete schema document: dialect, title and description, then ``body``."""
    return {"$schema": SCHEMA_DIALECT, "title": title, "description": description, **body}


def under(prefix: KeyPath, checks: tuple[Check, ...]) -> tuple[Check, ...]:
    """``checks`` of a fragment re-rooted where the fragment sits in a larger document."""
    return tuple(c.moved(tuple(prefix)) for c in checks)


def fragment(name: str, schema: dict[str, Any], checks: tuple[Check, ...] = (), **kw) -> FileKind:
    """A kind for part of a document (a config block, a command-line option), not registered."""
    return FileKind(name, name, lambda: {"$schema": SCHEMA_DIALECT, **schema}, checks, **kw)


# ---------------------------------------------------------------------------------------------
# Validation
# ---------------------------------------------------------------------------------------------


def validate(doc: LocatedDocument, kind: FileKind) -> None:
    """Check ``doc`` against ``kind``: schema, finiteness, then the kind's explicit checks.

    Parameters
    ----------
    doc : LocatedDocument
        The parsed file (YAML, or a CSV table read into its YAML form), with its lines.
    kind : FileKind
        What the file must be.

    Raises
    ------
    SpecError
        The first fault, as ``file:line: key.path: message``.
    """
    found = first_problem(doc.data, kind)
    if found is not None:
        path, message, at = found
        raise doc.error(path, message, at)


def first_problem(data: Any, kind: FileKind) -> Problem | None:
    """The fault :func:`validate` would report, or None when ``data`` is valid.

    Returns
    -------
    tuple or None
        ``(key path, message, key path whose line to show)``.
    """
    return _schema_problem(data, kind) or _finite_problem(data, ()) or _check_problem(data, kind)


def check_value(
    data: Any, kind: FileKind, file: str, path_text: Callable[[KeyPath], str] | None = None
) -> None:
    """Validate data that is not from a file (command-line options): errors carry no line.

    Parameters
    ----------
    data : Any
        The values, e.g. ``{"--grip-force": -5.0}``.
    kind : FileKind
        What they must be.
    file : str
        What the errors name as the file, e.g. ``"command line"``.
    path_text : callable, optional
        Renders a key path as the user wrote it (an option name).
    """
    validate(LocatedDocument(data, {}, file, path_text), kind)


def _finite_problem(value: Any, path: KeyPath) -> Problem | None:
    if isinstance(value, dict):
        for k, v in value.items():
            found = _finite_problem(v, (*path, k))
            if found:
                return found
    elif isinstance(value, list):
        for i, v in enumerate(value):
            found = _finite_problem(v, (*path, i))
            if found:
                return found
    elif isinstance(value, float) and not math.isfinite(value):
        return path, f"must be a finite number, got {show(value)}", path
    return None


def misfit(data: Any, kind: FileKind) -> tuple[int, int, int]:
    """How badly ``data`` misfits ``kind``'s schema, to tell kinds of one shape apart: the
    errors outside if/then/else (a conditional may hold only vacuously), minus the depth of the
    deepest of them (a file of the kind fails inside its values, a file of another kind at the
    keys it lacks), then all errors. ``(0, 0, 0)`` when the schema holds."""
    errors = list(kind.validator.iter_errors(data))
    plain = [e for e in errors if not _conditional(e)]
    return len(plain), -max((len(e.absolute_path) for e in plain), default=0), len(errors)


def _conditional(err: jsonschema.ValidationError) -> bool:
    return any(p in ("then", "else") for p in err.absolute_schema_path)


def _check_problem(data: Any, kind: FileKind) -> Problem | None:
    for check in kind.checks:
        for path, node in nodes(data, check.path):
            found = check.problem(node, path, kind)
            if found is not None:
                return found
    return None


def _keyword(err: jsonschema.ValidationError) -> str:
    # iter_errors names the keyword of every error it yields; the type allows it unset
    return err.validator if isinstance(err.validator, str) else ""


def _subschema(err: jsonschema.ValidationError) -> Mapping[str, Any]:
    # the schema holding the failed keyword; a bare true/false schema has no keywords to show
    return err.schema if isinstance(err.schema, Mapping) else {}


def _priority(err: jsonschema.ValidationError) -> tuple[int, int, int]:
    # Errors under if/then/else count last: their condition may hold only vacuously (an axis
    # without 'structure' matches every 'if'). Then an unknown key before a missing one (a
    # typo causes both), then the shallowest.
    conditional = int(_conditional(err))
    rank = {"additionalProperties": 0, "required": 1, "dependentRequired": 1}
    return conditional, rank.get(_keyword(err), 2), len(err.absolute_path)


def _leaf(err: jsonschema.ValidationError) -> jsonschema.ValidationError:
    """Inside anyOf/oneOf, the branch error that says most (a type mismatch says least)."""
    if err.validator not in ("anyOf", "oneOf") or not err.context:
        return err
    here = len(err.absolute_path)
    telling = [
        c
        for c in err.context
        if len(c.absolute_path) > here or c.validator not in ("type", "const", "enum")
    ]
    if not telling:
        return err
    return min((_leaf(c) for c in telling), key=_priority)


def _schema_problem(data: Any, kind: FileKind) -> Problem | None:
    errors = [_leaf(e) for e in kind.validator.iter_errors(data)]
    if not errors:
        return None
    err = min(errors, key=_priority)
    path = tuple(err.absolute_path)
    if err.validator == "additionalProperties" and isinstance(err.instance, dict):
        allowed = list((_subschema(err).get("properties") or {}).keys())
        extra = [k for k in err.instance if k not in allowed]
        if extra:
            key = extra[0]
            return (*path, key), _unknown(kind, (*path, key), key, allowed), (*path, key)
    return path, _describe(err, kind, path), path


def _unknown(kind: FileKind, path: KeyPath, key: Any, allowed: list[str]) -> str:
    noun = _lookup(kind.key_nouns, path) or "key"
    near = nearest(key, allowed)
    if near is not None:
        return f"unknown {noun} {show(key)} (did you mean {show(near)}?)"
    return f"unknown {noun} {show(key)} (allowed: {_names(allowed)})"


def _describe(err: jsonschema.ValidationError, kind: FileKind, path: KeyPath) -> str:
    msg = _message(err, kind, path)
    hint = _lookup(kind.hints, tuple(p for p in path if not isinstance(p, int)))
    return f"{msg} ({hint})" if hint and err.validator not in ("required",) else msg


def _message(err: jsonschema.ValidationError, kind: FileKind, path: KeyPath) -> str:
    # iter_errors sets the keyword's value and the instance (any JSON value) on every error
    want, got = cast(Any, err.validator_value), cast(Any, err.instance)
    v, schema = _keyword(err), _subschema(err)
    unit = _unit(path)
    simple = {
        "minimum": f"must be >= {human(want, 12)}{unit}, got {show(got)}",
        "exclusiveMinimum": f"must be > {human(want, 12)}{unit}, got {show(got)}",
        "maximum": f"must be <= {human(want, 12)}{unit}, got {show(got)}",
        "exclusiveMaximum": f"must be < {human(want, 12)}{unit}, got {show(got)}",
        "const": f"{show(got)} is not allowed here (expected {show(want)})",
        "pattern": f"{show(got)} does not match {want}",
        "minLength": f"must not be empty, got {show(got)}",
        "maxLength": f"is {len(got) if isinstance(got, str) else 0:,} characters long, at "
        f"most {f'{want:,}' if isinstance(want, int) else want}",
    }
    if v in simple:
        return simple[v] + (f" ({schema['title']})" if "title" in schema else "")
    if v == "required":
        missing = next(k for k in want if k not in got)
        noun = _lookup(kind.key_nouns, (*path, missing)) or "key"
        title = ((schema.get("properties") or {}).get(missing) or {}).get("title")
        return f"missing required {noun} {show(missing)}" + (f" ({title})" if title else "")
    if v == "dependentRequired":
        for key, needs in want.items():
            if key in got:
                for n in needs:
                    if n not in got:
                        return f"missing key {show(n)} (needed with {show(key)})"
    if v == "enum":
        near = nearest(got, [str(w) for w in want])
        guess = f"did you mean {show(near)}? " if near is not None else ""
        value_noun = _lookup(kind.value_nouns, path)
        if value_noun is None:
            return f"{show(got)} is not one of: {_names(want)}" + (
                f" ({guess[:-1]})" if guess else ""
            )
        value_noun = value_noun.format(key=path[-1] if path else "")
        return f"unknown {value_noun} {show(got)} ({guess}valid: {_names(want)})"
    if v in ("type", "anyOf", "oneOf"):
        # a document's own title names the file kind, not what is expected of it
        want_text = _expected(schema if path else {k: x for k, x in schema.items() if k != "title"})
        return f"expected {want_text}, got {show(got)}"
    if v == "minItems":
        if want == 1:
            return f"expected a non-empty list, got {show(got)}"
        return f"needs at least {want} items, got {len(got)}" + _titled(schema)
    if v == "maxItems":
        return f"takes at most {want} items, got {len(got)}" + _titled(schema)
    if v == "minProperties":
        noun = _lookup(kind.key_nouns, (*path, "*")) or "entry"
        return f"needs at least one {noun}" if want == 1 else f"needs at least {want} entries"
    if v == "uniqueItems":
        dup = next(x for i, x in enumerate(got) if x in got[:i])
        return f"values must differ ({show(dup)} is repeated)"
    return err.message


def _titled(schema: Mapping[str, Any]) -> str:
    return f" (expected {schema['title']})" if "title" in schema else ""

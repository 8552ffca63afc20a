"""Bounded reading of a user's YAML file.

Every reader of a user's YAML file (a scenario, a robot description) goes
through ``LoadYamlText``: it bounds the file's size, requires UTF-8 and one
syntactically valid document (errors give the line and column), and
refuses YAML anchors and aliases, whose nested expansion lets a 1 KB file
grow to gigabytes in the loader. Its errors name the file (and, for bad
bytes, the position).
"""

import dataclasses as dc
import math
import re

import yaml
from pydrake.common.yaml import yaml_load_typed

from incapability.models import InputError
from incapability.models.user_files import ReadUserText

# The largest YAML file read, bytes: a scenario or a robot is a few KB.
MAX_YAML_BYTES = 1 << 20
# An alias (*name) or an anchor (&name) outside quotes and comments.
_ALIAS = re.compile(r"(^|[\s\[\{,:\-?])([*&])[^\s,\[\]\{\}]+")


def _StripQuotedAndComments(line: str) -> str:
    out, quote = [], None
    for ch in line:
        if quote:
            if ch == quote:
                quote = None
            out.append(" ")
        elif ch in "'\"":
            quote = ch
            out.append(" ")
        elif ch == "#":
            break
        else:
            out.append(ch)
    return "".join(out)


def LoadYamlText(filename: str, *, error=InputError) -> str:
    """Returns the text of a YAML file, or raises ``error`` saying what is
    wrong with it (too large, not UTF-8, anchors or aliases)."""
    text = ReadUserText(
        filename, max_bytes=MAX_YAML_BYTES, kind="YAML input", error=error
    )
    for number, line in enumerate(text.splitlines(), start=1):
        match = _ALIAS.search(_StripQuotedAndComments(line))
        if match:
            kind = "alias" if match.group(2) == "*" else "anchor"
            raise error(
                f"{filename}: line {number}: YAML {kind}s are not supported "
                "in input files (write the value out)"
            )
    _CheckSyntax(text, filename, error)
    return text


def _CheckSyntax(text: str, filename: str, error):
    """Raises ``error`` with the file, line and column of a YAML syntax
    error (the typed loaders report it as a Python traceback), or if the
    file holds more than one document."""
    try:
        documents = list(yaml.compose_all(text, Loader=yaml.SafeLoader))
    except yaml.MarkedYAMLError as e:
        mark = e.problem_mark or e.context_mark
        where = (
            f"line {mark.line + 1}, column {mark.column + 1}: " if mark else ""
        )
        problem = e.problem or e.context or "not valid YAML"
        raise error(f"{filename}: {where}{problem}") from None
    except (yaml.YAMLError, RecursionError) as e:
        raise error(f"{filename}: not valid YAML ({e})") from None
    if not documents:
        raise error(f"{filename}: empty (no YAML document)")
    if len(documents) > 1:
        raise error(
            f"{filename}: {len(documents)} YAML documents; expected one"
        )


# What pydrake's typed loader raises for a document that does not fit the
# schema (a scalar where a mapping belongs asserts; an int too large for
# C++ overflows).
SCHEMA_ERRORS = (
    RuntimeError,
    ValueError,
    TypeError,
    AssertionError,
    AttributeError,
    KeyError,
    IndexError,
    OverflowError,
    RecursionError,
)


def _Short(value) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _TypeName(t) -> str:
    return getattr(t, "__name__", None) or str(t).replace("typing.", "")


def _BadField(schema, raw, defaults, prefix="") -> str:
    """Names the (nested) field of ``raw`` that does not fit ``schema`` and
    what that field expects (the typed loader's own messages may not)."""
    if not isinstance(raw, dict):
        where = f"field '{prefix.rstrip('.')}': " if prefix else ""
        return (
            f"{where}expected a mapping of {schema.__name__} fields, got "
            f"{_Short(raw)}"
        )
    fields = {f.name: f for f in dc.fields(schema)}
    for key, value in raw.items():
        path = f"{prefix}{key}"
        if key not in fields:
            return f"unknown field '{path}'; valid: {', '.join(sorted(fields))}"
        try:
            yaml_load_typed(
                schema=schema,
                data=yaml.safe_dump({key: value}),
                defaults=defaults,
            )
        except SCHEMA_ERRORS as e:
            field_type = fields[key].type
            if dc.is_dataclass(field_type):
                return _BadField(
                    field_type,
                    value,
                    getattr(defaults, key, None) or field_type(),
                    f"{path}.",
                )
            detail = str(e).splitlines()[0][:120] if str(e) else ""
            return (
                f"field '{path}': expected {_TypeName(field_type)}, got "
                f"{_Short(value)}" + (f" ({detail})" if detail else "")
            )
    return "does not fit the schema"


def LoadTyped(schema, text: str, filename: str, *, error, defaults=None):
    """``yaml_load_typed`` of a text from LoadYamlText, with every way the
    document can fail to fit ``schema`` reported as ``error`` naming the
    file and the field."""
    defaults = defaults if defaults is not None else schema()
    try:
        return yaml_load_typed(schema=schema, data=text, defaults=defaults)
    except SCHEMA_ERRORS:
        raw = yaml.safe_load(text)
        raise error(f"{filename}: {_BadField(schema, raw, defaults)}") from None


def _Fields(obj):
    if dc.is_dataclass(obj):
        return [f.name for f in dc.fields(obj)]
    return [f.name for f in getattr(type(obj), "__fields__", ())]


def Range(lo, hi) -> dict:
    """A dataclass field's metadata: the closed range CheckValues allows
    its number in (``dc.field(default=…, metadata=Range(lo, hi))``), so
    that a bound is declared beside its field."""
    return {"range": (lo, hi)}


def OneOf(values) -> dict:
    """A dataclass field's metadata: the strings CheckValues allows."""
    return {"choices": tuple(values)}


def CheckValues(obj, where: str, *, bounds: dict, choices: dict, error):
    """Raises ``error`` naming the first field of a loaded configuration
    (nested dataclasses, and pydrake configs with ``__fields__``) whose
    number is not finite or is outside its range, or whose string is not
    one of its choices. A dataclass field's range and choices are its
    metadata (Range, OneOf); ``bounds[path]`` and ``choices[path]`` give
    them for what cannot carry metadata (pydrake's configs, dict entries),
    and ``bounds["*"]`` every other number's. Paths are dotted field names
    (``plant.time_step``)."""

    def Visit(value, path, meta):
        if isinstance(value, bool) or value is None:
            return
        if isinstance(value, (int, float)):
            lo, hi = bounds.get(path) or meta.get("range") or bounds["*"]
            if not (math.isfinite(value) and lo <= value <= hi):
                raise error(
                    f"{where}: field '{path}': expected a finite number in "
                    f"[{lo:g}, {hi:g}], got {value!r}"
                )
        elif isinstance(value, str):
            allowed = choices.get(path) or meta.get("choices")
            if allowed is not None and value not in allowed:
                raise error(
                    f"{where}: field '{path}': expected one of "
                    f"{', '.join(map(repr, allowed))}, got {value!r}"
                )
        elif isinstance(value, (list, tuple)):
            for item in value:
                Visit(item, path, meta)
        else:
            metadata = (
                {f.name: f.metadata for f in dc.fields(value)}
                if dc.is_dataclass(value)
                else {}
            )
            for name in _Fields(value):
                prefix = f"{path}." if path else ""
                Visit(
                    getattr(value, name),
                    f"{prefix}{name}",
                    metadata.get(name, {}),
                )

    Visit(obj, "", {})

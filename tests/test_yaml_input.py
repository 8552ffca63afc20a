"""Bounded reading of a user's YAML (models/yaml_input.py): the text's
checks, the typed loader's errors by field, and the walk over bounds."""

import dataclasses as dc
import math

import pytest

import incapability.models.yaml_input as mut
from incapability.models import InputError


@dc.dataclass
class Inner:
    # A length, m.
    length: float = 1.0
    # One of a few names.
    mode: str = "a"


@dc.dataclass
class Outer:
    # How many.
    count: int = 2
    # A nested configuration.
    inner: Inner = dc.field(default_factory=Inner)
    # Several numbers.
    values: list[float] = dc.field(default_factory=lambda: [0.5])


def _File(tmp_path, text: str, name="in.yaml") -> str:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return str(path)


def test_a_plain_document_is_returned_as_written(tmp_path):
    text = "count: 3\ninner: {length: 2.5}\n"
    assert mut.LoadYamlText(_File(tmp_path, text)) == text


@pytest.mark.parametrize(
    "line, kind",
    [("a: &x 1", "anchor"), ("b: *x", "alias"), ("- [*x, 2]", "alias")],
)
def test_anchors_and_aliases_are_refused_with_their_line(tmp_path, line, kind):
    path = _File(tmp_path, f"name: t\n{line}\n")
    with pytest.raises(InputError, match=f"line 2: YAML {kind}s"):
        mut.LoadYamlText(path)


def test_an_ampersand_or_star_in_quotes_or_comments_is_text(tmp_path):
    text = "a: 'rock & *roll'\nb: \"x *y\"  # &not an anchor\n"
    assert mut.LoadYamlText(_File(tmp_path, text)) == text


def test_a_syntax_error_names_line_and_column(tmp_path):
    path = _File(tmp_path, "a: 1\nb: [1, 2\n")
    with pytest.raises(InputError, match=r"in\.yaml: line \d+, column \d+"):
        mut.LoadYamlText(path)


@pytest.mark.parametrize(
    "text, message",
    [("", "empty"), ("# nothing\n", "empty"), ("a: 1\n---\nb: 2\n", "2 YAML")],
)
def test_empty_or_several_documents_are_refused(tmp_path, text, message):
    with pytest.raises(InputError, match=message):
        mut.LoadYamlText(_File(tmp_path, text))


def test_the_size_bound_is_exact(tmp_path):
    # A comment line fills the file to MAX_YAML_BYTES exactly: it loads;
    # one byte more is refused.
    head = "a: 1\n#"
    fill = "x" * (mut.MAX_YAML_BYTES - len(head) - 1)
    ok = _File(tmp_path, head + fill + "\n", "ok.yaml")
    assert len(mut.LoadYamlText(ok)) == mut.MAX_YAML_BYTES
    big = _File(tmp_path, head + fill + "x\n", "big.yaml")
    with pytest.raises(InputError, match="big.yaml"):
        mut.LoadYamlText(big)


def test_the_error_class_is_the_callers(tmp_path):
    class MyError(InputError):
        pass

    with pytest.raises(MyError):
        mut.LoadYamlText(_File(tmp_path, "a: *b\n"), error=MyError)


def test_load_typed_fills_defaults_and_reads_nested_fields():
    loaded = mut.LoadTyped(
        Outer, "inner: {length: 0.25}\n", "f.yaml", error=InputError
    )
    assert loaded == Outer(inner=Inner(length=0.25))


@pytest.mark.parametrize(
    "text, message",
    [
        ("cuont: 1\n", "unknown field 'cuont'; valid: count, inner, values"),
        ("count: many\n", "field 'count': expected int, got 'many'"),
        ("inner: {lenght: 1}\n", "unknown field 'inner.lenght'"),
        ("inner: {length: [1]}\n", "field 'inner.length': expected float"),
        ("inner: 3\n", "field 'inner': expected a mapping of Inner"),
    ],
)
def test_load_typed_names_the_field_that_does_not_fit(text, message):
    with pytest.raises(InputError) as e:
        mut.LoadTyped(Outer, text, "f.yaml", error=InputError)
    assert str(e.value).startswith("f.yaml: ")
    assert message in str(e.value)


BOUNDS = {"*": (0.0, 10.0), "inner.length": (0.1, 2.0)}
CHOICES = {"inner.mode": ("a", "b")}


def _Check(obj):
    mut.CheckValues(
        obj, "f.yaml", bounds=BOUNDS, choices=CHOICES, error=InputError
    )


def test_check_values_accepts_values_on_the_bounds():
    _Check(Outer(count=10, inner=Inner(length=2.0, mode="b"), values=[0.0]))


@pytest.mark.parametrize(
    "obj, message",
    [
        (Outer(count=11), "field 'count': expected a finite number in [0, 10]"),
        (Outer(inner=Inner(length=0.05)), "field 'inner.length'"),
        (Outer(inner=Inner(length=math.nan)), "got nan"),
        (Outer(values=[1.0, math.inf]), "field 'values'"),
        (Outer(inner=Inner(mode="c")), "field 'inner.mode': expected one of"),
    ],
)
def test_check_values_names_the_first_field_out_of_bounds(obj, message):
    with pytest.raises(InputError) as e:
        _Check(obj)
    assert str(e.value).startswith("f.yaml: ")
    assert message in str(e.value)


def test_a_fields_range_and_choices_are_its_metadata():
    """CheckValues reads a dataclass field's Range and OneOf (declared
    beside the field), nested at any depth; a path in ``bounds`` wins, and
    ``bounds["*"]`` is every other number's."""
    import dataclasses as dc

    from incapability.models import InputError
    from incapability.models.yaml_input import CheckValues, OneOf, Range

    @dc.dataclass
    class Inner:
        gain: float = dc.field(default=1.0, metadata=Range(0.5, 2.0))
        mode: str = dc.field(default="a", metadata=OneOf(("a", "b")))
        free: float = 7.0

    @dc.dataclass
    class Outer:
        inner: Inner = dc.field(default_factory=Inner)

    def Check(value, bounds=None):
        CheckValues(
            value,
            "opts.yaml",
            bounds={"*": (0.0, 10.0), **(bounds or {})},
            choices={},
            error=InputError,
        )

    Check(Outer())
    with pytest.raises(InputError, match=r"'inner.gain'.*\[0.5, 2\], got 3"):
        Check(Outer(Inner(gain=3.0)))
    with pytest.raises(InputError, match=r"'inner.mode'.*'a', 'b', got 'c'"):
        Check(Outer(Inner(mode="c")))
    with pytest.raises(InputError, match=r"'inner.free'.*\[0, 10\]"):
        Check(Outer(Inner(free=11.0)))
    # The table's path overrides the field's own range.
    Check(Outer(Inner(gain=3.0)), bounds={"inner.gain": (0.0, 5.0)})

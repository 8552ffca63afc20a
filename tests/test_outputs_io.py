"""Output files (diagrams/outputs/io.py): written whole or not at all."""

import json
import math
import os

import pytest

import incapability.diagrams.outputs.io as mut


def _Leftovers(folder):
    return [p.name for p in folder.iterdir() if p.name.startswith(".")]


def test_a_write_replaces_the_file_whole(tmp_path):
    path = tmp_path / "sub" / "out.txt"
    assert mut.WriteAtomically(path, "first") == path.resolve()
    mut.WriteAtomically(path, b"second")
    assert path.read_bytes() == b"second"
    assert mut.WrittenFiles()[-1] == path.resolve()
    assert _Leftovers(path.parent) == []
    # The usual permissions, not mkstemp's private 0o600.
    umask = os.umask(0)
    os.umask(umask)
    assert path.stat().st_mode & 0o777 == 0o666 & ~umask


def test_an_error_while_writing_keeps_the_old_file(tmp_path):
    path = tmp_path / "out.txt"
    path.write_text("old")
    with pytest.raises(KeyboardInterrupt):
        with mut.AtomicPath(path) as tmp:
            tmp.write_text("half")
            raise KeyboardInterrupt
    assert path.read_text() == "old"
    assert _Leftovers(tmp_path) == []


def test_files_written_together_appear_together(tmp_path):
    a, b = tmp_path / "a.txt", tmp_path / "b.txt"
    a.write_text("old a")
    with pytest.raises(RuntimeError):
        with mut.WrittenTogether():
            mut.WriteAtomically(a, "new a")
            # Staged, not yet in place.
            assert a.read_text() == "old a"
            mut.WriteAtomically(b, "new b")
            raise RuntimeError("the command failed after writing both")
    assert a.read_text() == "old a" and not b.exists()
    assert _Leftovers(tmp_path) == []
    with mut.WrittenTogether():
        mut.WriteAtomically(a, "new a")
        with mut.WrittenTogether():  # nested: one group
            mut.WriteAtomically(b, "new b")
        assert not b.exists()
    assert a.read_text() == "new a" and b.read_text() == "new b"
    assert mut.WrittenFiles()[-2:] == [a.resolve(), b.resolve()]


@pytest.mark.parametrize("bad", ["", "is_a_dir", "through_a_file/x.txt"])
def test_a_path_that_cannot_be_written_names_itself(tmp_path, bad):
    (tmp_path / "is_a_dir").mkdir()
    (tmp_path / "through_a_file").write_text("a file, not a folder")
    path = "" if not bad else tmp_path / bad
    with pytest.raises(mut.OutputError) as e:
        mut.WriteAtomically(path, "x")
    assert (str(path) in str(e.value)) if bad else "empty" in str(e.value)


def test_json_has_no_nan():
    assert mut.FiniteOrNone(2) == 2.0
    assert mut.FiniteOrNone(math.nan) is None
    assert mut.FiniteOrNone(-math.inf) is None


def test_write_json_refuses_nan_and_writes_nothing(tmp_path):
    path = tmp_path / "x.json"
    with pytest.raises(ValueError):
        mut.WriteJson(path, {"x": math.nan})
    assert not path.exists() and _Leftovers(tmp_path) == []
    mut.WriteJson(path, {"x": [1.5]})
    assert json.loads(path.read_text()) == {"x": [1.5]}

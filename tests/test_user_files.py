import pytest

import incapability.models.user_files as mut
from incapability.models import InputError
from incapability.models.yaml_input import LoadYamlText


def test_text_size_and_encoding(tmp_path):
    path = tmp_path / "a.csv"
    path.write_bytes("\ufeffpid,x\n1,é\n".encode())
    # UTF-8 with or without a byte-order mark.
    assert mut.ReadUserText(path, max_bytes=100) == "pid,x\n1,é\n"
    with pytest.raises(InputError, match=r"a\.csv: 14 bytes; a file may"):
        mut.ReadUserText(path, max_bytes=10)
    path.write_bytes(b"pid,x\n1,2\n3,\xe9\n")
    with pytest.raises(InputError, match=r"a\.csv: line 3: byte 12 is not"):
        mut.ReadUserText(path, max_bytes=100)
    with pytest.raises(InputError, match=r"missing\.csv: cannot be read"):
        mut.ReadUserText(tmp_path / "missing.csv", max_bytes=100)


def test_yaml_inputs_go_through_it(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_bytes(b"a: 1\nb: \xff\n")
    with pytest.raises(InputError, match=r"s\.yaml: line 2: .*not UTF-8"):
        LoadYamlText(str(path))

"""`incapability report`'s command: a robot it cannot load is refused
before anything is simulated or written. (The report itself:
test_studies_report.py.)"""

import pytest

from incapability.diagrams.cli.main import main


def test_a_robot_it_cannot_load_is_exit_2_and_nothing_written(tmp_path, capsys):
    out = tmp_path / "report"
    assert (
        main(["report", "--out", str(out), "--quick", "--robot", "nobot"]) == 2
    )
    assert "unknown robot" in capsys.readouterr().err
    assert not out.exists()


def test_out_is_required_and_quick_a_flag(capsys):
    with pytest.raises(SystemExit) as e:
        main(["report", "--quick"])
    assert e.value.code == 2 and "--out" in capsys.readouterr().err

"""`incapability show`'s command: a task it cannot load is exit 2 with
nothing written, and the page's file is required. (The command writing
a page, and what the page shows: test_outputs_show.py, 3 s, not
repeated here; an unreachable target, written and marked:
tests/integration/test_show_unreachable.py.)"""

import pytest

from incapability.diagrams.cli.main import main


def test_a_task_it_cannot_load_is_exit_2_and_nothing_written(tmp_path, capsys):
    html = tmp_path / "show.html"
    assert main(["show", "no_such_task", "--html", str(html)]) == 2
    assert "unknown task 'no_such_task'" in capsys.readouterr().err
    assert not html.exists()


def test_html_is_required(capsys):
    with pytest.raises(SystemExit) as e:
        main(["show", "lift"])
    assert e.value.code == 2 and "--html" in capsys.readouterr().err

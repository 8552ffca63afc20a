"""`incapability bench`'s three subcommands through `main`: generate
writes a manifest of the tasks asked for, run and report refuse a folder
they cannot use with exit 2, and the bounds of the numbers are usage
errors. (A whole benchmark run: test_bench_runner.py.)"""

import json

import pytest

from incapability.diagrams.cli.main import main


def test_generate_writes_the_manifest_of_the_tasks_asked_for(tmp_path, capsys):
    out = tmp_path / "bench"
    assert (
        main(
            ["bench", "generate", "--n", "1", "--no-builtin", "--out", str(out)]
        )
        == 0
    )
    assert capsys.readouterr().out == (
        f"wrote 1 tasks (1 generated in 1 draws, 0 unreachable) to {out}\n"
    )
    manifest = json.loads((out / "bench.json").read_text())
    assert manifest["seed"] == 0 and manifest["robot"] == "pr2_like"
    (task,) = manifest["tasks"]
    assert (out / task["task"]).is_file()


@pytest.mark.parametrize(
    "argv, words",
    [
        (["bench", "run", "{tmp}/nowhere"], "nowhere: no such bench folder"),
        (["bench", "report", "{tmp}", "--out", "{tmp}/r"], "no results table"),
    ],
)
def test_a_folder_it_cannot_use_is_exit_2(tmp_path, capsys, argv, words):
    argv = [a.format(tmp=tmp_path) for a in argv]
    assert main(argv) == 2
    assert words in capsys.readouterr().err
    assert not (tmp_path / "r").exists()


@pytest.mark.parametrize(
    "argv",
    [
        ["bench"],
        ["bench", "generate", "--n", "-1", "--out", "x"],
        ["bench", "run", "x", "--workers", "0"],
        ["bench", "run", "x", "--timeout", "0.5"],
        ["bench", "run", "x", "--variants", "twice"],
    ],
)
def test_bad_arguments_are_usage_errors(argv, capsys):
    with pytest.raises(SystemExit) as e:
        main(argv)
    assert e.value.code == 2
    assert "usage: incapability bench" in capsys.readouterr().err

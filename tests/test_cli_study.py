"""`incapability study`'s subcommands through `main`, on what they refuse
before serving or analyzing anything (exit 2 naming it), and its lists'
spelling. (Making and serving a study: tests/integration/
test_study_cli.py; a bad condition for `make`: test_studies_materials.py,
since `make` first prints the design and its power analysis, 3 s.)"""

import pytest

import incapability.diagrams.cli.study as mut
from incapability.diagrams.cli.main import main


def test_lists_are_spaces_or_commas():
    assert mut._List(["lift,push", "pull", ",push_sideways,"]) == [
        "lift",
        "push",
        "pull",
        "push_sideways",
    ]


@pytest.mark.parametrize(
    "argv, words",
    [
        (["study", "serve", "{tmp}/nowhere"], "nowhere: cannot be read"),
        (
            ["study", "serve", "{tmp}", "--completion-url", "ftp://x"],
            "--completion-url 'ftp://x': expected an http(s) URL",
        ),
        (["study", "analyze", "{tmp}/none.csv"], "none.csv: cannot be read"),
    ],
)
def test_what_cannot_be_used_is_exit_2_and_nothing_written(
    tmp_path, capsys, argv, words
):
    out = tmp_path / "out"
    argv = [a.format(tmp=tmp_path) for a in argv]
    if argv[1] != "serve":
        argv += ["--out", str(out)]
    assert main(argv) == 2
    assert words in capsys.readouterr().err
    assert not out.exists()


@pytest.mark.parametrize(
    "argv",
    [
        ["study"],
        ["study", "serve", "x", "--port", "70000"],
        ["study", "analyze", "a.csv", "--out", "o", "--seed", "-1"],
        ["study", "make", "--out", "o", "--fps", "0"],
    ],
)
def test_bad_arguments_are_usage_errors(argv, capsys):
    with pytest.raises(SystemExit) as e:
        main(argv)
    assert e.value.code == 2
    assert "usage: incapability study" in capsys.readouterr().err

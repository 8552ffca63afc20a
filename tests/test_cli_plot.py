"""`incapability plot`: the two figures of a simulate log, written
together; a log that is not one is refused naming the key, and nothing is
written."""

import json

import pytest
from reaction_runs import DEFAULT_RUNS

from incapability.diagrams.cli.main import main
from incapability.diagrams.outputs.reaction_log import ReactionRunToJson
from incapability.diagrams.reaction import ReactionOptions
from incapability.models.scenario import LoadScenario

# pull_down's default run, which test_outputs_plots.py reads too.
pytestmark = pytest.mark.xdist_group(DEFAULT_RUNS)


@pytest.fixture(scope="module")
def log(reaction_runs):
    run = reaction_runs.Run(
        LoadScenario("pull_down"), options=ReactionOptions()
    )
    return ReactionRunToJson(run)


def test_plot_writes_the_timeline_and_the_body_paths(log, tmp_path, capsys):
    path = tmp_path / "log.json"
    path.write_text(json.dumps(log))
    assert main(["plot", str(path), "--out", str(tmp_path / "out")]) == 0
    out = capsys.readouterr().out
    for name in ("timeline.png", "body_paths.png"):
        png = (tmp_path / "out" / name).read_bytes()
        assert png.startswith(b"\x89PNG\r\n\x1a\n") and len(png) > 10_000
        assert f"wrote {tmp_path / 'out' / name}" in out


@pytest.mark.parametrize("key", ["detector", "times"])
def test_a_log_with_a_key_missing_is_refused_naming_it(
    log, tmp_path, capsys, key
):
    path = tmp_path / "log.json"
    path.write_text(json.dumps({k: v for k, v in log.items() if k != key}))
    assert main(["plot", str(path), "--out", str(tmp_path / "out")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("incapability: error: ") and repr(key) in err
    assert str(path) in err
    assert not (tmp_path / "out").exists()


def test_the_out_folder_is_required(capsys):
    with pytest.raises(SystemExit) as e:
        main(["plot", "log.json"])
    assert e.value.code == 2 and "--out" in capsys.readouterr().err

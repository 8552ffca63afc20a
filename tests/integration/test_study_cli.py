"""`incapability study make` and `video` from the command line, on a small
smoke size: the stimuli are the runs they show."""

import json
import signal
import subprocess
import sys

import av
import numpy as np
import pytest
from reaction_runs import DEFAULT_RUNS

import incapability.diagrams.studies.materials as materials
from incapability.diagrams.cli.main import main
from incapability.diagrams.outputs.reaction_log import LoadReactionRun
from incapability.diagrams.studies.report import ObservedDisplacements


def _Run(*args, timeout=600):
    return subprocess.run(
        [sys.executable, "-m", "incapability.diagrams.cli", *args],
        capture_output=True,
        text=True,
        timeout=timeout,
    )


# push's default run and its baseline, which test_reaction.py, the report
# and the study's stimuli read too: on their xdist worker they are
# simulated once.
@pytest.mark.xdist_group(DEFAULT_RUNS)
@pytest.mark.slow
def test_study_make_writes_a_video_and_a_log_per_condition(
    tmp_path, monkeypatch, reaction_runs, capsys
):
    """The command line's ``main``, simulating through the session's
    reaction runs (its code runs whole; a run the session has is not
    simulated again)."""
    monkeypatch.setattr(materials, "RunReaction", reaction_runs.Run)
    out = tmp_path / "study"
    code = main(
        [
            "study",
            "make",
            "--tasks",
            "push",
            "--out",
            str(out),
            "--size",
            "96x64",
            "--fps",
            "4",
            # In this process, where the session's runs are (worker
            # processes would simulate anew: test_studies_materials.py).
            "--jobs",
            "1",
        ]
    )
    printed = capsys.readouterr()
    assert code == 0, printed.err
    assert "Participants needed for 80% power" in printed.out
    study = json.loads((out / "study.json").read_text())
    assert study["conditions"] == ["expressive", "repeated-failure"]
    assert study["aids"] is False
    html = (out / "index.html").read_text()
    for condition in ("expressive", "repeated-failure"):
        assert f"videos/push_{condition}.mp4" in html
        log = json.loads((out / "logs" / f"push_{condition}.json").read_text())
        with av.open(str(out / "videos" / f"push_{condition}.mp4")) as video:
            frames = list(video.decode(video=0))
        # One frame per 1/4 s of the run the log records (± 1).
        assert abs(len(frames) - 4 * log["sim_time"]) <= 1.5
        assert (frames[0].width, frames[0].height) == (96, 64)
    # The two conditions are different runs: the attempt moves the body
    # along the push (+x), the baseline does not.
    expressive, baseline = (
        ObservedDisplacements(LoadReactionRun(out / "logs" / f"push_{c}.json"))
        for c in ("expressive", "repeated-failure")
    )
    assert expressive[0, 0] > 0.05
    assert not np.allclose(expressive, baseline)


def test_unknown_condition_and_bad_size_are_usage_errors(tmp_path):
    result = _Run(
        "study", "make", "--conditions", "gentle", "--out", str(tmp_path)
    )
    assert result.returncode == 2, result.stderr
    assert "unknown condition 'gentle'" in result.stderr
    result = _Run("video", "lift", "--size", "big", "--out", "x.mp4")
    assert result.returncode == 2 and "WIDTHxHEIGHT" in result.stderr
    assert "Traceback" not in result.stderr


def test_study_serve_listens_on_loopback_and_stops_on_sigint(tmp_path):
    from incapability.diagrams.studies.questionnaire import WriteStudy

    videos = {
        ("lift", c): f"videos/lift_{c}.mp4"
        for c in ("expressive", "repeated-failure")
    }
    WriteStudy(
        tasks=["lift"],
        conditions=["expressive", "repeated-failure"],
        videos=videos,
        out_dir=tmp_path,
    )
    bad = _Run("study", "serve", str(tmp_path), "--completion-url", "x")
    assert bad.returncode == 2 and "http(s) URL" in bad.stderr
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "incapability.diagrams.cli",
            "study",
            "serve",
            str(tmp_path),
            "--port",
            "0",
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        line = proc.stdout.readline()
        assert line.startswith("serving http://127.0.0.1:"), line
        port = int(line.split(":")[2].split("/")[0])
        import urllib.request

        with urllib.request.urlopen(f"http://127.0.0.1:{port}/") as r:
            page = r.read().decode()
        assert '"post_url": "submit"' in page
    finally:
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=30)
    assert proc.returncode == 130, err
    assert "Traceback" not in err

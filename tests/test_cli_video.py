"""`incapability video`'s command: a size, frame rate or task it cannot
use is refused before anything is simulated or written. (Rendering:
test_outputs_video.py.)"""

import pytest

from incapability.diagrams.cli.main import main


@pytest.mark.parametrize(
    "argv, words",
    [
        (
            ["video", "lift", "--size", "17x9"],
            "--size '17x9': expected WIDTHxHEIGHT",
        ),
        (
            ["video", "lift", "--size", "4000x2000"],
            "even numbers from 16 to 3840",
        ),
        (["video", "no_such_task"], "unknown task 'no_such_task'"),
    ],
)
def test_what_it_cannot_render_is_exit_2_and_nothing_written(
    tmp_path, capsys, argv, words
):
    out = tmp_path / "run.mp4"
    assert main([*argv, "--out", str(out)]) == 2
    assert words in capsys.readouterr().err
    assert not out.exists()


@pytest.mark.parametrize("fps", ["0", "500"])
def test_the_frame_rate_is_bounded(fps, capsys):
    with pytest.raises(SystemExit) as e:
        main(["video", "lift", "--out", "x.mp4", "--fps", fps])
    assert e.value.code == 2 and "--fps" in capsys.readouterr().err


@pytest.mark.parametrize("workers", ["0", "-1", "1.5", "17"])
def test_the_worker_count_is_bounded(workers, capsys):
    with pytest.raises(SystemExit) as e:
        main(["video", "lift", "--out", "x.mp4", "--workers", workers])
    assert e.value.code == 2 and "--workers" in capsys.readouterr().err

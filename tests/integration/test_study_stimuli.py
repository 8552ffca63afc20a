"""The study's stimuli as the paper's participants saw them: the robot
and the scene only. Checked on decoded video frames of `study make`'s
default output for the five tasks; then simulated participants who read
what the videos show are fooled the way a person can be: with the aids
off the expressive attempt conveys the goal better than the repeated
failure, with the aids on both are at the ceiling."""

import av
import numpy as np
import pytest
from reaction_runs import DEFAULT_RUNS
from study_browser import LaunchOrSkip

import incapability.diagrams.studies.materials as materials
from incapability.diagrams.outputs.reaction_log import LoadReactionRun
from incapability.diagrams.outputs.video import RenderRunVideo
from incapability.diagrams.studies.analysis import AnalyzeResponses
from incapability.diagrams.studies.fill import FillQuestionnaire
from incapability.diagrams.studies.participant import (
    MARKER_RGB,
    MarkerPixels,
    ParticipantOptions,
    SimulateAnswers,
    VideoEvidence,
)
from incapability.diagrams.studies.questionnaire import LoadStudy
from incapability.models.scenario import BuiltinTaskNames, LoadScenario

CONDITIONS = ["expressive", "repeated-failure"]
# Smoke size: big enough for a 3-pixel marker disc, a caption box, and the
# title and legend of aided videos beside the scene (at 128 × 80 they cover
# it, x_d included).
SIZE, FPS = (256, 160), 3.0
# The caption's box colour (outputs/video.py) and its tolerance.
CAPTION_RGB, CAPTION_TOLERANCE = (20, 20, 20), 25


def _Frames(path):
    with av.open(str(path)) as video:
        return [f.to_ndarray(format="rgb24") for f in video.decode(video=0)]


def CaptionPixels(frame) -> int:
    """Pixels of the caption box colour in the box's top-left corner
    (``video.Annotate`` draws it from (pad, pad), pad = max(3, h // 90),
    text from (2 pad, 2 pad)): the corner of the picture, where the scene
    shows background."""
    pad = max(3, frame.shape[0] // 90)
    corner = frame[pad + 1 : 2 * pad + 2, pad + 1 : 4 * pad + 2].astype(int)
    near = np.abs(corner - np.asarray(CAPTION_RGB)).max(axis=-1)
    return int((near < CAPTION_TOLERANCE).sum())


def AidPixels(frames) -> dict:
    """Per aid, the largest number of its pixels in any frame."""
    out = {
        k: max(len(MarkerPixels(f, rgb)) for f in frames)
        for k, rgb in MARKER_RGB.items()
    }
    out["caption"] = max(CaptionPixels(f) for f in frames)
    return out


# The expressive runs are the five tasks' default runs, which
# test_reaction.py reads too.
pytestmark = pytest.mark.xdist_group(DEFAULT_RUNS)


@pytest.fixture(scope="module")
def stimuli(tmp_path_factory, reaction_runs):
    """`study make`'s default stimuli of the five tasks, and the same runs
    rendered with the aids on (from the logs: the same motion).

    `study make` simulates through the session's reaction runs: its code
    runs whole, and a run the session already has (the expressive default
    runs of test_reaction.py) is not simulated again."""
    out = tmp_path_factory.mktemp("study")
    tasks = BuiltinTaskNames()
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(materials, "RunReaction", reaction_runs.Run)
        materials.MakeStudyMaterials(
            tasks=tasks, conditions=CONDITIONS, out=out, fps=FPS, size=SIZE
        )
    videos = {}
    for task in tasks:
        scenario = LoadScenario(task)
        for c in CONDITIONS:
            run = LoadReactionRun(out / "logs" / f"{task}_{c}.json")
            aided = RenderRunVideo(
                run=run,
                scenario=scenario,
                out=out / "aided" / f"{task}_{c}.mp4",
                fps=FPS,
                size=SIZE,
            )
            videos[task, c] = dict(
                run=run,
                scenario=scenario,
                plain=_Frames(out / "videos" / f"{task}_{c}.mp4"),
                aided=_Frames(aided),
            )
    return out, videos


@pytest.mark.slow
def test_default_study_videos_have_no_marker_or_caption_pixel(stimuli):
    out, videos = stimuli
    assert LoadStudy(out).aids is False
    for key, v in videos.items():
        assert AidPixels(v["plain"]) == dict(x_f=0, x_d=0, caption=0), key
        # The check can fail: the same run with the aids shows them all.
        aided = AidPixels(v["aided"])
        assert min(aided.values()) >= 3, (key, aided)


def _TopOne(videos, kind):
    """Per condition, the share of tasks whose noiseless simulated
    participant ranks the correct goal first from what the video shows."""
    options = ParticipantOptions(noise=0.0)
    top = {c: [] for c in CONDITIONS}
    for (task, c), v in videos.items():
        evidence = {
            cc: VideoEvidence(
                task=task,
                run=videos[task, cc]["run"],
                scenario=v["scenario"],
                frames=videos[task, cc][kind],
                weight=options.marker_weight,
            )
            for cc in CONDITIONS
        }
        a = SimulateAnswers(
            task=task,
            condition=c,
            displacements={k: e["displacements"] for k, e in evidence.items()},
            marker_scores={k: e["marker_scores"] for k, e in evidence.items()},
            rated_conditions=CONDITIONS,
            seed=0,
            options=options,
        )
        top[c].append(a.goal_ranking[0] == 0)
    return {c: float(np.mean(v)) for c, v in top.items()}


@pytest.mark.slow
def test_participants_reading_the_video_are_fooled_only_without_aids(stimuli):
    _, videos = stimuli
    plain = _TopOne(videos, "plain")
    aided = _TopOne(videos, "aided")
    assert plain["expressive"] > plain["repeated-failure"], plain
    assert aided == {"expressive": 1.0, "repeated-failure": 1.0}, aided


@pytest.mark.slow
def test_end_to_end_in_chromium_on_the_default_stimuli(stimuli, tmp_path):
    """Ten participants (one task each: ids 0-9 fill every task ×
    condition cell once) fill the real page in Chromium, answering from
    the videos; the analysis equals their answers."""
    out, videos = stimuli
    options = ParticipantOptions(noise=0.0)
    given = {}
    with LaunchOrSkip() as browser:
        for pid in map(str, range(2 * len(BuiltinTaskNames()))):

            def Answer(task, condition, rated, pid=pid):
                evidence = {
                    c: VideoEvidence(
                        task=task,
                        run=videos[task, c]["run"],
                        scenario=videos[task, c]["scenario"],
                        frames=videos[task, c]["plain"],
                        weight=options.marker_weight,
                    )
                    for c in rated
                }
                a = SimulateAnswers(
                    task=task,
                    condition=condition,
                    displacements={
                        c: e["displacements"] for c, e in evidence.items()
                    },
                    rated_conditions=rated,
                    seed=int(pid),
                    options=options,
                )
                given[pid, task] = (condition, a)
                return a

            text = FillQuestionnaire(
                browser=browser,
                page_path=out / "index.html",
                pid=pid,
                answer=Answer,
            )
            (tmp_path / f"{pid}.csv").write_text(text, encoding="utf-8")
    assert {c for c, _ in given.values()} == set(CONDITIONS)
    results = AnalyzeResponses(tmp_path, n_resamples=100)
    assert results.num_blocks == 2 * len(BuiltinTaskNames())
    for c in CONDITIONS:
        mine = [a.goal_ranking[0] == 0 for cc, a in given.values() if cc == c]
        assert results.estimates["goal_top1"][c].mean == pytest.approx(
            np.mean(mine)
        )

"""The study's stimuli: one simulated run per task and condition, its video
and its log, then the questionnaire page that shows them.

A condition is the robot's behaviour after the failure: ``expressive`` (the
paper's optimized attempt) or ``repeated-failure`` (its baseline, Sec. 7).
Each video is rendered from the run it shows (``RenderRunVideo`` of the
run, whose log is kept beside it), so a video is exactly that run. As the
paper's participants saw "the robot's motion and nothing else", a study
video shows the robot and the scene only: no x_f/x_d markers and no phase
captions, unless ``aids`` (``study make --aids``, for a pilot) turns them
on; the manifest records which (``Study.aids``).
"""

import dataclasses as dc
from pathlib import Path

from incapability.diagrams.outputs.io import WriteJson
from incapability.diagrams.outputs.reaction_log import ReactionRunToJson
from incapability.diagrams.outputs.video import RenderRunVideo, SceneRenderer
from incapability.diagrams.reaction import ReactionOptions
from incapability.diagrams.reaction_run import RunReaction
from incapability.diagrams.studies.questionnaire import WriteStudy
from incapability.models import InputError
from incapability.models.scenario import LoadScenario

# Condition name -> the sequencer's baseline (None: the expressive attempt).
CONDITIONS = {"expressive": None, "repeated-failure": "repeated-failure"}


def ConditionBaseline(condition: str) -> str | None:
    if condition not in CONDITIONS:
        raise InputError(
            f"unknown condition {condition!r}: expected one of "
            f"{', '.join(CONDITIONS)}"
        )
    return CONDITIONS[condition]


def MakeStudyMaterials(
    *,
    tasks: list[str],
    conditions: list[str],
    out: Path,
    robot: str | None = None,
    options: ReactionOptions | None = None,
    fps: float = 30.0,
    size: tuple[int, int] = (1280, 720),
    post_url: str | None = None,
    aids: bool = False,
    every_task: bool = False,
    progress=lambda message: None,
) -> Path:
    """Simulates every task × condition, renders ``out/videos/TASK_COND.mp4``
    and keeps its log in ``out/logs/``, then writes ``out/index.html``.
    Returns the page's path."""
    for condition in conditions:
        ConditionBaseline(condition)
    out = Path(out)
    options = options or ReactionOptions()
    videos = {}
    for task in tasks:
        scenario = LoadScenario(task, robot=robot)
        renderer = SceneRenderer(scenario=scenario)
        for condition in conditions:
            progress(f"{scenario.name}, {condition}: simulating")
            run = RunReaction(
                scenario,
                options=dc.replace(
                    options,
                    sequencer=dc.replace(
                        options.sequencer,
                        baseline=ConditionBaseline(condition),
                    ),
                ),
            )
            name = f"{scenario.name}_{condition}"
            WriteJson(out / "logs" / f"{name}.json", ReactionRunToJson(run))
            progress(f"{scenario.name}, {condition}: rendering")
            RenderRunVideo(
                run=run,
                scenario=scenario,
                out=out / "videos" / f"{name}.mp4",
                fps=fps,
                size=size,
                renderer=renderer,
                caption=aids,
                markers=aids,
            )
            videos[scenario.name, condition] = f"videos/{name}.mp4"
    return WriteStudy(
        tasks=[LoadScenario(t, robot=robot).name for t in tasks],
        conditions=list(conditions),
        videos=videos,
        out_dir=out,
        post_url=post_url,
        aids=aids,
        every_task=every_task,
    )

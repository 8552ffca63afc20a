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

With ``jobs`` > 1 the task × condition stimuli are made in that many
worker processes (each simulates its run and renders its video; a run is
single-threaded physics and VTK's software renderer mostly one core, so
two processes on two cores make the whole study in about half the time:
``benchmarks/video_speed.py``). A worker renders into a private folder and
hands back its log and its video, and this process writes both, so a
study's files still appear together or not at all (``WrittenTogether``).
"""

import concurrent.futures
import copyreg
import dataclasses as dc
import multiprocessing
import shutil
import signal
import tempfile
from pathlib import Path

from pydrake.multibody.plant import MultibodyPlantConfig

from incapability.diagrams.outputs.io import WriteAtomically, WriteJson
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


@dc.dataclass(frozen=True)
class Stimulus:
    """One video of the study: a task in one condition, and how to make
    it."""

    task: str
    condition: str
    robot: str | None
    options: ReactionOptions
    fps: float
    size: tuple[int, int]
    aids: bool


@dc.dataclass(frozen=True)
class MadeStimulus:
    """What making a Stimulus gives: the run's log (JSON) and the video's
    file, under the scenario's name."""

    name: str
    condition: str
    log: dict
    video: Path


def MakeStimulus(
    stimulus: Stimulus,
    video: Path,
    renderer: SceneRenderer | None = None,
    progress=lambda message: None,
) -> MadeStimulus:
    """Simulates the stimulus's run and renders its video to ``video``.
    ``renderer``: a SceneRenderer of the same scenario to reuse."""
    scenario = LoadScenario(stimulus.task, robot=stimulus.robot)
    options = stimulus.options
    progress(f"{scenario.name}, {stimulus.condition}: simulating")
    run = RunReaction(
        scenario,
        options=dc.replace(
            options,
            sequencer=dc.replace(
                options.sequencer,
                baseline=ConditionBaseline(stimulus.condition),
            ),
        ),
    )
    progress(f"{scenario.name}, {stimulus.condition}: rendering")
    video = RenderRunVideo(
        run=run,
        scenario=scenario,
        out=video,
        fps=stimulus.fps,
        size=stimulus.size,
        renderer=renderer or SceneRenderer(scenario=scenario),
        caption=stimulus.aids,
        markers=stimulus.aids,
    )
    return MadeStimulus(
        name=scenario.name,
        condition=stimulus.condition,
        log=ReactionRunToJson(run),
        video=Path(video),
    )


def _PlantConfig(fields: dict) -> MultibodyPlantConfig:
    return MultibodyPlantConfig(**fields)


def _ReducePlantConfig(config: MultibodyPlantConfig):
    return _PlantConfig, (
        {f.name: getattr(config, f.name) for f in config.__fields__},
    )


# ReactionOptions.plant is a pydrake MultibodyPlantConfig, which does not
# pickle; a worker gets its fields (its serialization fields, as for YAML).
copyreg.pickle(MultibodyPlantConfig, _ReducePlantConfig)


def _IgnoreInterrupts():
    """A worker's start: the parent owns Ctrl-C and SIGTERM (it shuts the
    pool down and ends the command), so a worker prints no traceback."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    signal.signal(signal.SIGTERM, signal.SIG_DFL)


def _MadeInProcess(stimuli, out, progress):
    """The stimuli made one after another here, one renderer per task,
    each video written in place."""
    renderers = {}
    for stimulus in stimuli:
        key = (stimulus.task, stimulus.robot)
        if key not in renderers:
            renderers[key] = SceneRenderer(
                scenario=LoadScenario(stimulus.task, robot=stimulus.robot)
            )
        yield MakeStimulus(
            stimulus,
            _VideoPath(out, renderers[key].scenario.name, stimulus.condition),
            renderers[key],
            progress,
        )


def _MadeInWorkers(stimuli, out, jobs, progress):
    """The stimuli made by ``jobs`` worker processes (spawned: a fresh
    interpreter, nothing of this one's state but the stimulus), in the
    order they finish, each video rendered into a private folder under ``out``
    and then written in place here; the first error is raised once the
    others are cancelled."""
    folder = Path(tempfile.mkdtemp(prefix=".stimuli-", dir=out))
    context = multiprocessing.get_context("spawn")
    pool = concurrent.futures.ProcessPoolExecutor(
        max_workers=jobs, mp_context=context, initializer=_IgnoreInterrupts
    )
    try:
        futures = [
            pool.submit(MakeStimulus, s, folder / f"{i}.mp4")
            for i, s in enumerate(stimuli)
        ]
        progress(f"{len(futures)} stimuli in {jobs} worker processes")
        # As they finish: a failed stimulus ends the study at once.
        for future in concurrent.futures.as_completed(futures):
            made = future.result()
            video = _VideoPath(out, made.name, made.condition)
            WriteAtomically(video, made.video.read_bytes())
            made.video.unlink()
            progress(f"{made.name}, {made.condition}: made")
            yield dc.replace(made, video=video)
    except BaseException:
        # An error or an interrupt: the workers' jobs are abandoned now,
        # not finished (a run takes up to a minute).
        _Terminate(pool)
        raise
    finally:
        pool.shutdown(wait=True, cancel_futures=True)
        shutil.rmtree(folder, ignore_errors=True)


def _Terminate(pool: concurrent.futures.ProcessPoolExecutor):
    """Ends a pool's worker processes at once (Python 3.14's
    ``terminate_workers``; before it, the pool's own process table)."""
    terminate = getattr(pool, "terminate_workers", None)
    if terminate is not None:
        terminate()
        return
    for process in list((getattr(pool, "_processes", None) or {}).values()):
        process.terminate()


def _VideoPath(out: Path, name: str, condition: str) -> Path:
    return out / "videos" / f"{name}_{condition}.mp4"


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
    jobs: int = 1,
    progress=lambda message: None,
) -> Path:
    """Simulates every task × condition, renders ``out/videos/TASK_COND.mp4``
    and keeps its log in ``out/logs/``, then writes ``out/index.html``;
    ``jobs`` worker processes make the stimuli (1: this process). Returns
    the page's path."""
    for condition in conditions:
        ConditionBaseline(condition)
    if not (isinstance(jobs, int) and jobs >= 1):
        raise InputError(f"study jobs {jobs!r}: expected an integer ≥ 1")
    out = Path(out)
    options = options or ReactionOptions()
    for task in tasks:
        LoadScenario(task, robot=robot)  # a wrong task fails here, at once
    stimuli = [
        Stimulus(task, c, robot, options, fps, tuple(size), aids)
        for task in tasks
        for c in conditions
    ]
    videos = {}
    if jobs == 1 or len(stimuli) == 1:
        made_all = _MadeInProcess(stimuli, out, progress)
    else:
        out.mkdir(parents=True, exist_ok=True)
        made_all = _MadeInWorkers(
            stimuli, out, min(jobs, len(stimuli)), progress
        )
    for made in made_all:
        name = f"{made.name}_{made.condition}"
        WriteJson(out / "logs" / f"{name}.json", made.log)
        videos[made.name, made.condition] = f"videos/{name}.mp4"
    return WriteStudy(
        tasks=[LoadScenario(t, robot=robot).name for t in tasks],
        conditions=list(conditions),
        videos=videos,
        out_dir=out,
        post_url=post_url,
        aids=aids,
        every_task=every_task,
    )

"""`incapability report`: the paper's results, reproduced in simulation.

One run writes REPORT.md and PNG figures: Section 4's comparison, the
computational observer's goal recognition for the attempt against the
repeated-failure baseline next to the paper's human figures, repetition and
timing conditions, and planning and simulation speed. Everything in it is
simulation: no person rated these motions.
"""

import time
from pathlib import Path

import numpy as np

from incapability.diagrams.outputs.figures import AttemptGridPng
from incapability.diagrams.outputs.io import WriteAtomically
from incapability.diagrams.outputs.plots import (
    BodyPaths,
    BodyPathsPng,
    TimelinePng,
)
from incapability.diagrams.planning import MakeAttemptProblem
from incapability.diagrams.reaction import (
    ReactionOptions,
)
from incapability.diagrams.reaction_run import ReactionRun, RunReaction
from incapability.diagrams.studies.analysis import PAPER
from incapability.diagrams.studies.comparison import (
    SECTION_4,
    ComparisonCells,
    Contrasts,
    ContrastsToMarkdown,
    RowsToMarkdown,
    RunComparison,
    SideBySideMarkdown,
)
from incapability.diagrams.studies.goal_observer import CANDIDATES, InferGoal
from incapability.diagrams.studies.legibility_observer import (
    Legibility,
    SeenPath,
)
from incapability.models.scenario import BuiltinTaskNames, LoadScenario
from incapability.systems.attempt_optimization import COSTS, PlanAttempt
from incapability.systems.similarity import DISTANCES
from incapability.systems.task_sequencing import (
    REACTING,
    Phase,
    SequencerOptions,
)

# The paper's main study (Sec. 7), for comparison.


def ObservedDisplacements(
    run: ReactionRun, kind: Phase = Phase.ATTEMPT
) -> np.ndarray:
    """Mean displacement of each body point (base, shoulder, elbow, ee)
    from the start to the end of the phases of ``kind`` (attempt_k), (4,
    3)."""
    moves = []
    for start, end in _Phases(run, kind):
        paths = BodyPaths(run, [run.PositionsAt(start), run.PositionsAt(end)])
        moves.append([paths[b][1] - paths[b][0] for b in paths])
    if not moves:
        return np.zeros((4, 3))
    return np.mean(moves, axis=0)


def _Phases(run: ReactionRun, kind: Phase) -> list[tuple[float, float]]:
    """(start, end) of each phase of ``kind`` (not merged: each attempt is
    seen on its own)."""
    return [(p.start, p.end) for p in run.phases if p.kind is kind]


def ObservedLegibility(
    run: ReactionRun,
    task: str,
    kind: Phase = Phase.ATTEMPT,
    *,
    candidates: list | None = None,
):
    """The legibility observer's P(correct goal) (Dragan and Srinivasa's
    legibility of the seen path, legibility_observer.Legibility), averaged
    over the phases of ``kind`` (attempt_k); None if there are none.
    ``candidates``: the statements, the correct one first (default: the
    study's for ``task``)."""
    t = run.times
    reach = float(np.linalg.norm(run.x_d - run.FailurePoint()))
    scores = []
    for start, end in _Phases(run, kind):
        inside = (t >= start) & (t <= end)
        if inside.sum() < 2:
            continue
        path = SeenPath(BodyPaths(run, run.positions[inside]))
        inference = Legibility(
            path,
            CANDIDATES[task] if candidates is None else candidates,
            reach=reach,
        )
        scores.append(float(inference.probabilities[0]))
    return float(np.mean(scores)) if scores else None


def Recognition(task: str, run: ReactionRun) -> dict:
    candidates = CANDIDATES[task]
    inference = InferGoal(ObservedDisplacements(run), candidates)
    legible = ObservedLegibility(run, task)
    return dict(
        p_legible=np.nan if legible is None else legible,
        task=task,
        top=inference.top(),
        correct_top=bool(inference.ranks[0] == 1),
        rank=int(inference.ranks[0]),
        p_correct=float(inference.probabilities[0]),
        inference=inference,
    )


def _Table(head, rows) -> str:
    lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    lines += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(lines) + "\n"


def _Durations(run: ReactionRun) -> dict[str, float]:
    return {p.name: p.end - p.start for p in run.phases}


def _ReportTasks(quick: bool) -> list[str]:
    """The tasks of goal recognition, c_ee and speed (sections 1, 2, 4)."""
    return ["lift", "push"] if quick else BuiltinTaskNames()


def _CompareTasks(quick: bool) -> list[str]:
    """The tasks of the cost × distance comparison (section 1)."""
    return ["lift"] if quick else ["lift", "push"]


def _TimingConditions(quick: bool) -> list[tuple[str, str, int]]:
    """(attempt speed, rewind speed, repetitions) of section 3."""
    conditions = [("fast", "moderate", 3), ("moderate", "moderate", 3)]
    if not quick:
        conditions += [("slow", "moderate", 3), ("fast", "moderate", 1)]
    return conditions


def ReportSteps(quick: bool = False) -> int:
    """How many times MakeReport calls its ``progress``: one per plan of the
    comparison, then per task its c_ee plan, its two simulated runs and its
    speed measurement, and one per timing condition."""
    comparison = len(ComparisonCells(dict.fromkeys(_CompareTasks(quick))))
    return (
        comparison
        + 4 * len(_ReportTasks(quick))
        + len(_TimingConditions(quick))
    )


def _Quiet(what: str):
    """A progress callback that says nothing."""


def MakeReport(
    out: Path, *, quick: bool = False, progress=None, robot: str | None = None
) -> Path:
    """Runs everything and writes ``out``/REPORT.md; returns its path.

    ``progress``, if given, is called with a message naming the section
    and the step after each of the ReportSteps(quick) steps (a plan, a
    simulated run, a speed measurement)."""
    start = time.perf_counter()
    out = Path(out)
    step = progress or _Quiet
    tasks = _ReportTasks(quick)
    md = [
        "# Expressing Robot Incapability, reproduced in simulation\n",
        "Made by `incapability report"
        + (" --quick" if quick else "")
        + "`. Every number is from simulation on this machine; the goal "
        "recognition is a computational observer "
        "(`incapability.diagrams.studies.goal_observer`), not people.\n",
    ]

    problems = {
        t: MakeAttemptProblem(LoadScenario(t, robot=robot)) for t in tasks
    }
    md += _CostSection(out, quick, tasks, problems, step)
    recognition, runs, walls = _RecognitionSection(out, tasks, robot, step)
    md += recognition
    md += _TimingSection(quick, robot, step)
    md += _SpeedSection(quick, tasks, problems, runs, walls, step)
    md.append(f"\nThe report took {time.perf_counter() - start:.0f} s.\n")
    return WriteAtomically(out / "REPORT.md", "".join(md))


def _CostSection(out, quick, tasks, problems, step) -> list[str]:
    """1. Section 4: every cost × distance, and c_ee on every task."""
    md = []
    compare_tasks = _CompareTasks(quick)
    rows, results = RunComparison(
        {t: problems[t] for t in compare_tasks},
        progress=lambda what: step(f"1. cost × distance: {what}"),
    )
    md.append("\n## 1. Cost functions and distance metrics (paper Sec. 4)\n\n")
    md.append(
        "Every cost × distance in both kinematics settings: full forward "
        "kinematics, and the paper's (its footnote 3: the non-base body "
        "points computed with the base held at ξ_0). Largest body-point "
        "motion from ξ_0 to ξ_T and mean cos with x_d − x_f, side by "
        "side:\n\n"
    )
    md.append(SideBySideMarkdown(rows))
    md.append(
        "\nThe paper's contrasts on lift and push, judged in each setting "
        "(thresholds in `comparison.Contrasts`, fixed before measuring):"
        "\n\n"
    )
    md.append(
        ContrastsToMarkdown(
            Contrasts(rows, results, {t: problems[t] for t in compare_tasks})
        )
    )
    md.append("\nEvery row:\n\n")
    md.append(RowsToMarkdown(rows))
    for task in compare_tasks:
        p = problems[task]
        png = AttemptGridPng(
            p.planning_scene.robot,
            results,
            task,
            p.target,
            p.x_d,
            COSTS,
            DISTANCES,
        )
        WriteAtomically(out / f"compare_{task}.png", png)
        md.append(f"\n![{task}](compare_{task}.png)\n")
    ee_rows = []
    for task in tasks:
        r = PlanAttempt(problems[task], SECTION_4)
        d = problems[task].x_d - problems[task].target
        mean = np.mean(
            [r.displacements[b] for b in ("base", "shoulder", "elbow")], 0
        )
        cos = float(
            mean @ d / (np.linalg.norm(mean) * np.linalg.norm(d) + 1e-12)
        )
        ee_rows.append(
            [task]
            + [
                f"{np.linalg.norm(r.displacements[b]):.3f}"
                for b in ("base", "shoulder", "elbow")
            ]
            + [f"{cos:+.2f}", f"{1000 * r.solve_time_s:.0f}"]
        )
        step(f"1. c_ee: {task}")
    md.append("\nc_ee with d_proj (k = 3, λ = 20, α = 0.3) on every task:\n\n")
    md.append(
        _Table(
            ["task", "base m", "shoulder m", "elbow m", "mean cos", "plan ms"],
            ee_rows,
        )
    )

    return md


def _RecognitionSection(out, tasks, robot, step):
    """2. Goal recognition: the attempt against the repeated-failure
    baseline, by the observers; returns the section, the runs and their
    wall times (by task and condition)."""
    md = []
    md.append("\n## 2. Goal recognition (paper Sec. 7), by the observer\n\n")
    recognition = {"attempt": [], "baseline": []}
    runs, walls = {}, {}
    for task in tasks:
        scenario = LoadScenario(task, robot=robot)
        for condition, baseline in (
            ("attempt", None),
            ("baseline", "repeated-failure"),
        ):
            wall = time.perf_counter()
            run = RunReaction(scenario, baseline=baseline)
            walls[task, condition] = time.perf_counter() - wall
            runs[task, condition] = run
            recognition[condition].append(Recognition(task, run))
            step(f"2. goal recognition: {task}, {condition}")
    md += _RecognitionTables(tasks, recognition)
    first = tasks[0]
    WriteAtomically(
        out / f"timeline_{first}.png", TimelinePng(runs[first, "attempt"])
    )
    WriteAtomically(
        out / f"paths_{first}.png", BodyPathsPng(runs[first, "attempt"])
    )
    md.append(
        f"\n![timeline](timeline_{first}.png)\n\n![paths](paths_{first}.png)\n"
    )

    return md, runs, walls


def _RecognitionTables(tasks, recognition) -> list[str]:
    """Section 2's prose and tables: per task, then overall beside the
    paper's participants, of the observers' ``recognition`` (by
    condition, a Recognition per task in the order of ``tasks``)."""
    md = []
    rows = []
    for task_index, task in enumerate(tasks):
        a = recognition["attempt"][task_index]
        b = recognition["baseline"][task_index]
        rows.append(
            [
                task,
                f"{a['top']} ({a['p_correct']:.2f})",
                a["rank"],
                f"{a['p_legible']:.2f}",
                f"{b['top']} ({b['p_correct']:.2f})",
                b["rank"],
                f"{b['p_legible']:.2f}",
            ]
        )
    md.append(
        "Most probable goal (probability of the correct goal) and rank of "
        "the correct goal, for the optimized attempt and for the "
        "repeated-failure baseline. The observer sees the body points' "
        "mean displacement over the fast phases (the attempts; for the "
        "baseline, its return to ξ_0). P legible: the legibility "
        "observer's probability of the correct goal (Dragan and "
        "Srinivasa's model over the seen path, "
        "`incapability.diagrams.studies.legibility_observer`), averaged "
        "over those phases.\n\n"
    )
    md.append(
        _Table(
            [
                "task",
                "attempt: top goal",
                "rank",
                "P legible",
                "baseline: top goal",
                "rank",
                "P legible",
            ],
            rows,
        )
    )
    md += _RecognitionOverall(recognition)
    return md


def _RecognitionOverall(recognition) -> list[str]:
    """Section 2's overall table beside the paper's participants, and
    what it does not reproduce."""
    md = []
    summary = []
    for name, index in (("attempt", 0), ("baseline", 1)):
        r = recognition[name]
        summary.append(
            [
                name,
                f"{np.mean([x['correct_top'] for x in r]):.0%}",
                f"{PAPER['goal_top1'][index]:.0%}",
                f"{np.mean([x['rank'] for x in r]):.2f}",
                f"{PAPER['goal_rank'][index]:.2f}",
                f"{np.mean([x['p_correct'] for x in r]):.2f}",
                f"{np.nanmean([x['p_legible'] for x in r]):.2f}",
            ]
        )
    md.append("\nOverall, next to the paper's participants:\n\n")
    md.append(
        _Table(
            [
                "condition",
                "correct goal first (observer)",
                "(paper, people)",
                "mean rank (observer)",
                "(paper)",
                "P(correct) (observer)",
                "P(correct) (legibility)",
            ],
            summary,
        )
    )
    cause = PAPER["cause_rank"]
    md.append(
        f"\nNot reproduced: the cause of incapability (paper: mean rank "
        f"{cause[0]} against {cause[1]}) and the perception and collaboration "
        "ratings; the observer has no model of causes or attitudes.\n"
    )
    return md


def _TimingSection(quick, robot, step) -> list[str]:
    """3. Repetition and timing, on push."""
    md = []
    md.append(
        "\n## 3. Timing and repetition (paper Sec. 5–6), in simulation\n\n"
    )
    scenario = LoadScenario("push", robot=robot)
    rows = []
    for attempt, rewind, n in _TimingConditions(quick):
        options = ReactionOptions(
            sequencer=SequencerOptions(
                attempt_speed=attempt, rewind_speed=rewind, repetitions=n
            )
        )
        run = RunReaction(scenario, options=options)
        d = _Durations(run)
        r = Recognition("push", run)
        reaction = sum(
            p.end - p.start for p in run.phases if p.kind in REACTING
        )
        rows.append(
            [
                f"{attempt}/{rewind}",
                n,
                f"{d['attempt_1']:.2f}",
                f"{d['rewind_1']:.2f}",
                f"{reaction:.1f}",
                f"{r['p_correct']:.2f}",
                f"{1000 * run.max_ee_drift_attempt():.1f}",
            ]
        )
        step(f"3. timing: {attempt}/{rewind}, N = {n}")
    md.append(
        "push. The observer sees directions only, so it cannot prefer a "
        "timing or a number of repetitions (the paper's participants "
        "preferred Fast/Moderate and N = 3); what simulation can say is "
        "the motion's durations and whether the hand stays put.\n\n"
    )
    md.append(
        _Table(
            [
                "attempt/rewind",
                "N",
                "attempt s",
                "rewind s",
                "reaction s",
                "P(correct)",
                "hand drift mm",
            ],
            rows,
        )
    )

    return md


def _SpeedSection(quick, tasks, problems, runs, walls, step) -> list[str]:
    """4. Planning and simulation speed on this machine."""
    md = []
    md.append("\n## 4. Speed on this machine\n\n")
    rows = []
    for task in tasks:
        times = []
        for _ in range(3 if quick else 5):
            t0 = time.perf_counter()
            PlanAttempt(problems[task])
            times.append(time.perf_counter() - t0)
        run = runs[task, "attempt"]
        plan = run.plans[0].planning_time_s if run.plans else float("nan")
        rows.append(
            [
                task,
                f"{1000 * np.median(times):.0f}",
                f"{1000 * plan:.0f}",
                f"{run.sim_time / walls[task, 'attempt']:.2f}",
            ]
        )
        step(f"4. speed: {task}")
    md.append(
        "The paper: about 0.5 s per solve with a fixed base, a few seconds "
        "with a moving base (TrajOpt, OpenRAVE). Here: PlanAttempt's whole "
        "call (median), the reaction latency of the simulated run, and its "
        "real-time factor (diagram build included). "
        "`benchmarks/plan_speed.py` and `benchmarks/simulate_speed.py` "
        "measure them with more runs.\n\n"
    )
    md.append(
        _Table(
            ["task", "plan ms", "reaction latency ms", "real-time factor"], rows
        )
    )
    return md

"""How far q_goal (the tool at x_d) keeps from the fixed scene, with the
goal IK's collision constraint (MakeNominalTask now) and without it (as
it was solved before: IkProblem.min_distance None).

For each task, q_f is solved as MakeNominalTask does, then the goal's
IK twice, in GoalContext's context (the robot's pairs with the task
object filtered): once with no collision constraint (as before), once
as MakeNominalTask solves it now (SolveGoal). Prints, per task, the
nearest unfiltered pair of a robot body at the old goal (the fixed
scene, or the robot itself), its signed distance, the new goal's, max
|Δq| between the two goals, and whether the new goal is unreachable;
then the counts.

    python benchmarks/goal_clearance.py --builtin
    python benchmarks/goal_clearance.py /tmp/bench/tasks/*.yaml
"""

import argparse
import dataclasses as dc
import time

import numpy as np

from incapability.diagrams.scene import (
    MakePlanningScene,
    SolveTaskConfigurations,
)
from incapability.diagrams.task_execution import (
    GoalContext,
    GoalProblem,
    SolveGoal,
)
from incapability.models.scenario import (
    BuiltinTaskNames,
    LoadScenario,
    ScenarioError,
)
from incapability.systems.kinematics import SolveIkFromSeeds
from incapability.systems.robot_model import CollidingPairs

# Pairs farther than this are not measured, m.
MAX_DISTANCE = 0.05
# What counts as a changed goal, rad or m.
CHANGED = 1e-6


@dc.dataclass
class GoalRow:
    task: str
    # None: x_f itself unreachable (the goal was not solved).
    old_pair: str | None = None
    old_distance: float = np.inf
    new_distance: float = np.inf
    max_dq: float = 0.0
    new_unreachable: bool = False
    old_unreachable: bool = False
    note: str = ""


def _Nearest(planning_scene, context, q) -> tuple[str, float]:
    plant = planning_scene.plant
    plant_context = plant.GetMyMutableContextFromRoot(context)
    plant.SetPositions(plant_context, q)
    pairs = CollidingPairs(
        plant,
        plant_context,
        max_distance=MAX_DISTANCE,
        instance=planning_scene.robot.instance,
    )
    if not pairs:
        return "-", np.inf
    return f"{pairs[0].body_a} ↔ {pairs[0].body_b}", pairs[0].distance


def MeasureGoal(scenario) -> GoalRow:
    row = GoalRow(task=scenario.name)
    planning_scene = MakePlanningScene(scenario)
    try:
        q_f = SolveTaskConfigurations(planning_scene, scenario).q_f
    except ScenarioError as e:
        row.note = f"x_f: {str(e)[:60]}"
        return row
    context = GoalContext(planning_scene)
    new_problem = GoalProblem(planning_scene, context, scenario, q_f)
    old_problem = dc.replace(new_problem, min_distance=None)
    old = SolveIkFromSeeds(planning_scene, context, old_problem, spread=0.3)
    new = SolveGoal(planning_scene, context, new_problem)
    row.old_unreachable = not old.success
    row.new_unreachable = not new.success
    if old.success:
        row.old_pair, row.old_distance = _Nearest(
            planning_scene, context, old.q
        )
    if new.success:
        _, row.new_distance = _Nearest(planning_scene, context, new.q)
    if old.success and new.success:
        row.max_dq = float(np.max(np.abs(new.q - old.q)))
    return row


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("tasks", nargs="*", help="scenario YAML files")
    parser.add_argument(
        "--builtin",
        action="store_true",
        help="the built-in tasks for pr2_like and mobile_ur",
    )
    parser.add_argument(
        "--margin", type=float, default=0.002, help="IK's clearance, m"
    )
    args = parser.parse_args()
    scenarios = [LoadScenario(path) for path in args.tasks]
    if args.builtin:
        for robot in ("pr2_like", "mobile_ur"):
            for name in BuiltinTaskNames():
                scenario = LoadScenario(name, robot=robot)
                scenario.name = f"{name}/{robot}"
                scenarios.append(scenario)
    rows, start = [], time.perf_counter()
    print(
        f"{'task':28} {'old nearest pair':58} {'old mm':>7} "
        f"{'new mm':>7} {'max|dq|':>8} new"
    )
    for scenario in scenarios:
        row = MeasureGoal(scenario)
        rows.append(row)
        status = "unreachable" if row.new_unreachable else ""
        print(
            f"{row.task:28} {row.old_pair or row.note:58} "
            f"{1000 * row.old_distance:7.1f} {1000 * row.new_distance:7.1f} "
            f"{row.max_dq:8.2g} {status}",
            flush=True,
        )
    solved = [r for r in rows if r.old_pair is not None]
    print(f"\n{len(rows)} tasks, {time.perf_counter() - start:.0f} s")
    print(f"x_f unreachable (not measured): {len(rows) - len(solved)}")
    print(
        "old goal unreachable even unconstrained: "
        f"{sum(r.old_unreachable for r in rows)}"
    )
    print(
        f"old goal overlapping (< 0): {sum(r.old_distance < 0 for r in solved)}"
    )
    print(
        f"old goal within the margin (< {1000 * args.margin:g} mm): "
        f"{sum(r.old_distance < args.margin for r in solved)}"
    )
    print(
        f"new goal differs by > {CHANGED:g}: "
        f"{sum(r.max_dq > CHANGED for r in solved)}"
    )
    print(
        "new goal unreachable (old reachable): "
        f"{sum(r.new_unreachable and not r.old_unreachable for r in rows)}"
    )


if __name__ == "__main__":
    main()

"""Wall time of PlanAttempt with the paper's defaults, per task.

Prints, per task, the median and 95th percentile (and min–max) over
repeated runs of the whole call (ξ_0 candidates, q_d, both stages, all
candidates) and of the winning candidate's solve. The paper reports about
0.5 s per solve with a fixed base and a few seconds with a moving base.
"""

import argparse
import dataclasses as dc
import time

import numpy as np

from incapability.diagrams.planning import MakeAttemptProblem
from incapability.models.robot import BuiltinRobotNames
from incapability.models.scenario import BuiltinTaskNames, LoadScenario
from incapability.systems.attempt_optimization import (
    AttemptOptions,
    PlanAttempt,
)


def _Repeat(problem, options, runs):
    PlanAttempt(problem, options)  # Warm-up (imports, first solver call).
    whole, single = [], []
    for _ in range(runs):
        start = time.perf_counter()
        result = PlanAttempt(problem, options)
        whole.append(time.perf_counter() - start)
        single.append(result.single_solve_time_s)
        assert result.success, result.status
    return np.array(whole), np.array(single), result


def Measure(
    task: str, runs: int, options: AttemptOptions, robot: str | None = None
) -> dict:
    scenario = LoadScenario(task, robot=robot)
    problem = MakeAttemptProblem(scenario)
    whole, single, result = _Repeat(problem, options, runs)
    # The paper's selection: refine every candidate, keep the best.
    every = dc.replace(options, refine_all_candidates=True)
    whole_all, _, result_all = _Repeat(problem, every, runs)
    return dict(
        robot=problem.planning_scene.robot.config.name,
        task=task,
        base="moves" if scenario.base_free else "fixed",
        whole=whole,
        single=single,
        whole_all=whole_all,
        candidates=result.seeds_tried,
        objective=result.objective,
        objective_all=result_all.objective,
    )


def _Cell(x):
    return (
        f"{1000 * np.median(x):6.1f} {1000 * np.percentile(x, 95):6.1f} "
        f"({1000 * x.min():.0f}–{1000 * x.max():.0f})"
    )


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--runs", type=int, default=10)
    parser.add_argument("--tasks", nargs="+", default=BuiltinTaskNames())
    parser.add_argument(
        "--robot",
        nargs="+",
        default=BuiltinRobotNames(),
        help="robots (built-in names or YAML files); default: every built-in",
    )
    args = parser.parse_args()
    options = AttemptOptions()
    print(
        f"PlanAttempt, defaults (T = {options.num_steps}, "
        f"{options.num_seeds} seeds + q_f, collision constraints on), "
        f"{args.runs} runs; ms: median p95 (min–max)\n"
    )
    print(
        "| robot | task | base | candidates | whole call | single solve | "
        "refine all: whole call | objective (refine all) |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for robot in args.robot:
        for task in args.tasks:
            _Row(Measure(task, args.runs, options, robot))


def _Row(m):
    print(
        f"| {m['robot']} | {m['task']} | {m['base']} | {m['candidates']} | "
        f"{_Cell(m['whole'])} | {_Cell(m['single'])} | "
        f"{_Cell(m['whole_all'])} | "
        f"{m['objective']:.4f} ({m['objective_all']:.4f}) |"
    )


if __name__ == "__main__":
    main()

"""Real-time factor of each task's full reaction scenario, and the reaction
latency (wall time from the detection event to the attempt being ready).

The real-time factor is simulated time / wall time of SimulateReaction
(diagram build excluded). The latency is the planner's wall time for the
first plan (PlanReaction, which includes ξ_0 candidates, both stages and
the transition); re-plans before repetitions 2 and 3 are listed apart.
"""

import argparse
import time

import numpy as np

from incapability.diagrams.reaction import (
    MakeReactionDiagram,
    ReactionOptions,
    SimulateReaction,
)
from incapability.models.scenario import BuiltinTaskNames, LoadScenario


def Measure(task: str, runs: int, capable: bool) -> dict:
    scenario = LoadScenario(task)
    rtf, latency, replans, build = [], [], [], []
    for _ in range(runs):
        start = time.perf_counter()
        MakeReactionDiagram(scenario, capable=capable)
        build.append(time.perf_counter() - start)
        start = time.perf_counter()
        reaction, context, _ = SimulateReaction(
            scenario, capable=capable, options=ReactionOptions()
        )
        # SimulateReaction builds the diagram too: subtract that time.
        wall = time.perf_counter() - start - build[-1]
        rtf.append(context.get_time() / wall)
        plans = reaction.planner.plans(
            reaction.planner.GetMyContextFromRoot(context)
        )[1:]
        if plans:
            latency.append(plans[0].planning_time_s)
            replans += [p.planning_time_s for p in plans[1:]]
    return dict(
        rtf=np.array(rtf),
        latency=np.array(latency),
        replans=np.array(replans),
        build=np.array(build),
        sim_time=context.get_time(),
    )


def _Cell(x, scale=1.0, fmt="{:.2f}"):
    if len(x) == 0:
        return "–"
    m, lo, hi = (
        fmt.format(scale * v) for v in (np.median(x), x.min(), x.max())
    )
    return f"{m} ({lo}–{hi})"


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--tasks", nargs="+", default=BuiltinTaskNames())
    args = parser.parse_args()
    print(
        f"SimulateReaction, defaults, {args.runs} runs per row; "
        "median (min–max)\n"
    )
    print(
        "| task | variant | simulated s | real-time factor | reaction latency "
        "ms | re-plan ms | diagram build s |"
    )
    print("|---|---|---|---|---|---|---|")
    for task in args.tasks:
        for capable in (False, True):
            m = Measure(task, args.runs, capable)
            print(
                f"| {task} | {'capable' if capable else 'incapable'} | "
                f"{m['sim_time']:.1f} | {_Cell(m['rtf'])} | "
                f"{_Cell(m['latency'], 1000, '{:.0f}')} | "
                f"{_Cell(m['replans'], 1000, '{:.0f}')} | "
                f"{_Cell(m['build'])} |"
            )


if __name__ == "__main__":
    main()

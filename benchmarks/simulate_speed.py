"""Real-time factor of each task's full reaction scenario, and the reaction
latency (wall time from the detection event to the attempt being ready).

The real-time factor is simulated time / wall time of SimulateReaction
(the diagram is built before the clock starts). The latency is the
planner's wall time for the first plan (PlanReaction, which includes ξ_0
candidates, both stages and the transition); re-plans before repetitions 2
and 3 are listed apart. A bare plant row gives the physics' own speed: the
same plant (robot, scene, contact grasp, lock) stepping with no controller,
detector or planner, for the same simulated time, measured right after
each full run; full / bare is their ratio per run (issue 23's target:
≥ 0.8), which a busy machine disturbs less than either factor.
"""

import argparse
import time

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder

from incapability.diagrams.reaction import MakeReactionDiagram
from incapability.diagrams.reaction_run import SimulateReaction
from incapability.diagrams.task_execution import AddTaskPlant
from incapability.models.robot import BuiltinRobotNames
from incapability.models.scenario import BuiltinTaskNames, LoadScenario


def Measure(task: str, runs: int, capable: bool, robot: str) -> dict:
    scenario = LoadScenario(task, robot=robot)
    rtf, latency, replans, build, bare = [], [], [], [], []
    for _ in range(runs):
        start = time.perf_counter()
        diagram = MakeReactionDiagram(scenario, capable=capable)
        build.append(time.perf_counter() - start)
        run = SimulateReaction(diagram)
        rtf.append(run.sim_time / run.wall_time)
        if run.plans:
            latency.append(run.plans[0].planning_time_s)
            replans += [p.planning_time_s for p in run.plans[1:]]
        bare.append(_BarePlantRtf(scenario, capable, run.sim_time))
    return dict(
        rtf=np.array(rtf),
        bare=np.array(bare),
        latency=np.array(latency),
        replans=np.array(replans),
        build=np.array(build),
        sim_time=run.sim_time,
    )


def _BarePlantRtf(scenario, capable, duration) -> float:
    """Real-time factor of the plant alone (actuation held at zero)."""
    builder = DiagramBuilder()
    task_plant = AddTaskPlant(builder, scenario, capable=capable)
    plant = task_plant.plant
    diagram = builder.Build()
    simulator = Simulator(diagram)
    context = plant.GetMyMutableContextFromRoot(simulator.get_mutable_context())
    robot = task_plant.handles.robot
    plant.get_actuation_input_port(robot).FixValue(
        context, np.zeros(plant.num_actuators(robot))
    )
    start = time.perf_counter()
    simulator.AdvanceTo(duration)
    return duration / (time.perf_counter() - start)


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
    parser.add_argument(
        "--robot",
        nargs="+",
        default=["pr2_like"],
        help=f"robots, of {', '.join(BuiltinRobotNames())}",
    )
    args = parser.parse_args()
    print(
        f"SimulateReaction, defaults, {args.runs} runs per row; "
        "median (min–max)\n"
    )
    print(
        "| robot | task | variant | simulated s | real-time factor | bare "
        "plant real-time factor | full / bare (target ≥ 0.8) | reaction "
        "latency ms (p95) | re-plan ms | diagram build s |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|")
    for robot in args.robot:
        for task in args.tasks:
            for capable in (False, True):
                m = Measure(task, args.runs, capable, robot)
                p95 = (
                    f" ({1000 * np.percentile(m['latency'], 95):.0f})"
                    if len(m["latency"])
                    else ""
                )
                print(
                    f"| {robot} | {task} | "
                    f"{'capable' if capable else 'incapable'} | "
                    f"{m['sim_time']:.1f} | {_Cell(m['rtf'])} | "
                    f"{_Cell(m['bare'])} | "
                    f"{_Cell(m['rtf'] / m['bare'])} | "
                    f"{_Cell(m['latency'], 1000, '{:.0f}')}{p95} | "
                    f"{_Cell(m['replans'], 1000, '{:.0f}')} | "
                    f"{_Cell(m['build'])} |"
                )


if __name__ == "__main__":
    main()

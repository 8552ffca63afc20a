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

The bare plant goes limp (zero actuation): it drops its grasp, so its
physics is cheaper than a run's. A second baseline, "replayed", is the
same plant with the run's own C++ controller (PD, inverse dynamics,
counterbalance) driven by a C++ TrajectorySource replaying the run's
logged command (a cubic spline through the commanded positions at the
log period; velocity and acceleration its derivatives) and the same lock:
the physics of the run without any of the Python systems (sequencer,
detector, planner, object point). full / replayed is what those systems
cost.
"""

import argparse
import time

import numpy as np
from pydrake.systems.analysis import Simulator
from pydrake.systems.framework import DiagramBuilder
from pydrake.systems.primitives import TrajectorySource
from pydrake.trajectories import PiecewisePolynomial

from incapability.diagrams.reaction import MakeReactionDiagram
from incapability.diagrams.reaction_run import SimulateReaction
from incapability.diagrams.task_execution import (
    AddRobotController,
    AddTaskPlant,
)
from incapability.models.robot import BuiltinRobotNames
from incapability.models.scenario import BuiltinTaskNames, LoadScenario


def Measure(task: str, runs: int, capable: bool, robot: str) -> dict:
    scenario = LoadScenario(task, robot=robot)
    rtf, latency, replans, build, bare, replayed = [], [], [], [], [], []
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
        replayed.append(_ReplayedRtf(scenario, diagram, run))
    return dict(
        rtf=np.array(rtf),
        bare=np.array(bare),
        replayed=np.array(replayed),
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


def _ReplayedRtf(scenario, diagram, run) -> float:
    """Real-time factor of the run's plant, lock and C++ controller alone,
    replaying the run's commanded positions (no Python system)."""
    options = diagram.options
    builder = DiagramBuilder()
    task_plant = AddTaskPlant(
        builder,
        scenario,
        capable=diagram.capable,
        plant_config=options.plant,
        give_way_time=options.give_way_time,
    )
    plant, handles = task_plant.plant, task_plant.handles
    q_s = diagram.nominal.Opened(diagram.nominal.q_s)
    plant.SetDefaultPositions(handles.robot, q_s)
    controller = AddRobotController(
        builder, plant, handles, diagram.nominal.q_s
    )
    times, q = run.times, run.commanded_positions.T
    keep = np.concatenate([[True], np.diff(times) > 0])
    position = PiecewisePolynomial.CubicWithContinuousSecondDerivatives(
        times[keep], q[:, keep], np.zeros(q.shape[0]), np.zeros(q.shape[0])
    )
    # [q; v] from the spline and its derivative (nq = nv for the built-in
    # robots' planar bases).
    desired = builder.AddSystem(
        TrajectorySource(position, output_derivative_order=1)
    )
    acceleration = builder.AddSystem(TrajectorySource(position.derivative(2)))
    builder.Connect(
        desired.get_output_port(), controller.get_desired_state_input_port()
    )
    builder.Connect(
        acceleration.get_output_port(),
        controller.get_desired_acceleration_input_port(),
    )
    simulator = Simulator(builder.Build())
    start = time.perf_counter()
    simulator.AdvanceTo(run.sim_time)
    return run.sim_time / (time.perf_counter() - start)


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
        "plant real-time factor | full / bare (target ≥ 0.8) | replayed "
        "real-time factor | full / replayed | reaction latency ms (p95) | "
        "re-plan ms | diagram build s |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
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
                    f"{_Cell(m['replayed'])} | "
                    f"{_Cell(m['rtf'] / m['replayed'])} | "
                    f"{_Cell(m['latency'], 1000, '{:.0f}')}{p95} | "
                    f"{_Cell(m['replans'], 1000, '{:.0f}')} | "
                    f"{_Cell(m['build'])} |"
                )


if __name__ == "__main__":
    main()

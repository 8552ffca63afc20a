"""Does an open-hand push keep the hand at x_f? Drift against the press.

Per push task (built-in names or scenario YAML paths, e.g. a bench
folder's tasks/table_box_0008.yaml), per attempt press (m beyond x_f;
``push_press_distance``) and per allowed turn of the hand (rad;
``push_orientation_tolerance``): the incapable reaction's drift (the tool
point's largest distance from the measured x_f during the attempts and rewinds),
the fingertips' part of it (the point 2 cm ahead of the tool point, from
where it was when the attempts began), the hand's largest turn from its
orientation at the first attempt, and the wall time.

    python benchmarks/push_drift.py --tasks push push_sideways \\
        --press 0.015 0.005 --turn 0.1 0.01
"""

import argparse
import dataclasses as dc
import itertools
import time

import numpy as np
from pydrake.math import RotationMatrix

from incapability.diagrams.reaction import MakeReactionDiagram, ReactionOptions
from incapability.diagrams.reaction_run import SimulateReaction
from incapability.models.scenario import LoadScenario

# The closed fingertips' face, ahead of the PR2-like's tool point, m.
TIP = np.array([0.02, 0.0, 0.0])


def Measure(scenario, press: float, turn: float) -> dict:
    options = dc.replace(
        ReactionOptions(),
        push_press_distance=press,
        push_orientation_tolerance=turn,
    )
    diagram = MakeReactionDiagram(scenario, options=options)
    start = time.perf_counter()
    run = SimulateReaction(diagram)
    wall = time.perf_counter() - start
    plant = diagram.plant()
    handles = diagram.task_plant.handles
    frame = handles.robot_model.ee_frame
    context = plant.CreateDefaultContext()
    mask = run.reacting()
    poses = []
    for x in run.plant_states[mask]:
        plant.SetPositionsAndVelocities(context, x)
        poses.append(frame.CalcPoseInWorld(context))
    tips = np.array([X @ TIP for X in poses])
    R0 = poses[0].rotation()
    turn = max(
        RotationMatrix(R0.inverse() @ X.rotation()).ToAngleAxis().angle()
        for X in poses
    )
    return {
        "drift": run.max_ee_drift_attempt(),
        "tip": float(np.max(np.linalg.norm(tips - tips[0], axis=1))),
        "turn": float(turn),
        "fallback": any(p.fallback for p in run.plans),
        "wall": wall,
    }


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--tasks", nargs="+", default=["push", "push_sideways"])
    parser.add_argument(
        "--press", nargs="+", type=float, default=[0.015, 0.005]
    )
    parser.add_argument("--turn", nargs="+", type=float, default=[0.1, 0.01])
    args = parser.parse_args()
    print(
        "| task | press mm | turn rad | drift mm | fingertips moved mm "
        "| hand turned deg | fallback | wall s |"
    )
    print("|---|---|---|---|---|---|---|---|")
    for task in args.tasks:
        scenario = LoadScenario(task)
        for press, turn in itertools.product(args.press, args.turn):
            m = Measure(scenario, press, turn)
            print(
                f"| {task} | {1000 * press:.0f} | {turn:g} | "
                f"{1000 * m['drift']:.1f} | "
                f"{1000 * m['tip']:.1f} | {np.degrees(m['turn']):.1f} | "
                f"{'yes' if m['fallback'] else 'no'} | {m['wall']:.0f} |",
                flush=True,
            )


if __name__ == "__main__":
    main()

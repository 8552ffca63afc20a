"""Does the contact grasp hold? Each task held at the robot's effort limits.

Per robot, task and variant: SimulateNominalTask (the robot at x_f closes
its gripper, commands the task's motion at its effort limits and holds),
then the slip of the hand on the object from the closed grasp on (the tool
point's motion in the object's frame), the object point's displacement,
the hand's distance from x_d at the end, and the wall time.
"""

import argparse
import time

import numpy as np

from incapability.diagrams.task_execution import SimulateNominalTask
from incapability.models.robot import BuiltinRobotNames
from incapability.models.scenario import BuiltinTaskNames, LoadScenario


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--robot", nargs="+", default=BuiltinRobotNames())
    parser.add_argument("--tasks", nargs="+", default=BuiltinTaskNames())
    args = parser.parse_args()
    print(
        "| robot | task | variant | slip mm | object moved mm | hand to x_d "
        "mm | wall s |"
    )
    print("|---|---|---|---|---|---|---|")
    for robot in args.robot:
        for task in args.tasks:
            scenario = LoadScenario(task, robot=robot)
            for capable in (False, True):
                start = time.perf_counter()
                r = SimulateNominalTask(scenario, capable=capable)
                wall = time.perf_counter() - start
                error = r.tool_displacement - (scenario.x_d - scenario.x_f)
                print(
                    f"| {robot} | {task} | "
                    f"{'capable' if capable else 'incapable'} | "
                    f"{1000 * r.slip:.1f} | "
                    f"{1000 * np.linalg.norm(r.object_displacement):.1f} | "
                    f"{1000 * np.linalg.norm(error):.1f} | {wall:.1f} |",
                    flush=True,
                )


if __name__ == "__main__":
    main()

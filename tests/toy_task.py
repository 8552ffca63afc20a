"""A toy nominal task for the sequencer's tests: two arm joints and two
fingers, no plant."""

import dataclasses as dc

import numpy as np

from incapability.systems.task_sequencing import NominalTask

# Positions of the toy robot: two arm joints, then two fingers.
N = 4


def ToyNominal(**fields) -> NominalTask:
    """q_s → q_pre → q_f along the first joint, the goal beyond, fingers
    open at 0.04 and commanded to 0; ``fields`` replace any of them."""
    nominal = NominalTask(
        q_s=np.array([0.0, 0.0, 0.04, 0.04]),
        q_pre=np.array([0.5, 0.0, 0.04, 0.04]),
        q_f=np.array([0.6, 0.0, 0.04, 0.04]),
        q_goal=np.array([0.8, 0.0, 0.0, 0.0]),
        fingers=[2, 3],
        gripper_open=0.04,
        gripper_command=0.0,
    )
    return dc.replace(nominal, **fields)

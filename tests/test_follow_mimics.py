"""The one mimic coupling (models.robot.FollowMimics) and its two users."""

import numpy as np

from incapability.models.robot import FollowMimics
from incapability.systems.task_sequencing import NominalTask


def test_follow_mimics_by_hand():
    q = np.array([0.0, 0.4, 7.0])
    out = FollowMimics(q, [(0, 1, -2.0, 0.1), (2, 1, 1.0, 0.0)])
    np.testing.assert_allclose(out, [-0.7, 0.4, 0.4])
    # A copy: the input is not changed.
    np.testing.assert_array_equal(q, [0.0, 0.4, 7.0])


def test_the_nominal_gripper_moves_the_followers_with_the_fingers():
    zero = np.zeros(4)
    dut = NominalTask(
        q_s=zero,
        q_pre=zero,
        q_f=zero,
        q_goal=zero,
        fingers=[1],
        gripper_open=0.5,
        gripper_command=0.1,
        mimics=[(3, 1, 2.0, 0.05)],
    )
    np.testing.assert_allclose(dut.Opened(zero), [0, 0.5, 0, 1.05])
    np.testing.assert_allclose(dut.Closed(zero), [0, 0.1, 0, 0.25])

"""The default view of a task, shared by Meshcat recordings and videos."""

import numpy as np

from incapability.models.scenario import Scenario


def CameraPose(scenario: Scenario, offset=(0.0, 0.0, 0.0), *, wide=False):
    """Camera and target in the world: from the robot's right side and a
    little above for motions along x or z, from behind and to the right for
    motions along y (the paper's figures are side views)."""
    target = 0.5 * np.asarray(scenario.x_f) + np.array([0.0, 0.0, 0.35])
    target = target + np.asarray(offset)
    d = np.abs(np.asarray(scenario.displacement))
    eye = (
        np.array([-1.7, -1.0, 0.8])
        if d[1] > max(d[0], d[2])
        else np.array([0.3, -1.9, 0.6])
    )
    if wide:
        eye = 1.8 * eye
    return target + eye, target

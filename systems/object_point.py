"""ObjectPoint: where a point fixed to the task object is, and its
velocity (the point that started at x_f, which the detector and the run's
record measure)."""

import numpy as np
from pydrake.math import RigidTransform
from pydrake.multibody.math import SpatialVelocity
from pydrake.systems.framework import BasicVector, LeafSystem


def ObjectPointMotion(X_WB: RigidTransform, V_WB: SpatialVelocity, p_BO):
    """(p_WO, v_WO): the point O fixed in body B at p_BO (B's frame), and
    its velocity v_WO = v_WBo + ω_WB × p_BoO_W, world frame, m and m/s."""
    p_BO = np.asarray(p_BO, dtype=float)
    p_WO = X_WB @ p_BO
    p_BO_W = X_WB.rotation() @ p_BO
    v_WO = V_WB.translational() + Cross(V_WB.rotational(), p_BO_W)
    return p_WO, v_WO


def Cross(a, b) -> np.ndarray:
    """a × b of two 3-vectors: np.cross's operations in its order (so the
    same floats), without its axis handling, which cost a tenth of a
    reaction run's Python time at the detector's 200 Hz."""
    a0, a1, a2 = a
    b0, b1, b2 = b
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


class ObjectPoint(LeafSystem):
    """The world position and velocity of a point fixed to one body of a
    plant, from the plant's body poses and velocities (as the manipulation
    course's ExtractPose reads ``body_poses``).

    .. pydrake_system::

        name: ObjectPoint
        input_ports:
        - body_poses
        - body_spatial_velocities
        output_ports:
        - point
        - velocity

    ``point`` is p_WO and ``velocity`` v_WO (world frame, m, m/s) of the
    point O of ``body`` that is at ``p_WO0`` when the plant is at its
    default positions.

    Args:
        plant: the finalized MultibodyPlant whose ports feed the inputs.
        body: the body the point is fixed to.
        p_WO0: where the point is at the plant's default positions, world
            frame, m (the task's x_f).
    """

    def __init__(self, *, plant, body, p_WO0):
        LeafSystem.__init__(self)
        self._index = int(body.index())
        X_WB0 = body.EvalPoseInWorld(plant.CreateDefaultContext())
        # O in the body's frame.
        self._p_BO = X_WB0.inverse() @ np.asarray(p_WO0, dtype=float)
        # The plant's own port types (as ExtractPose declares its input).
        self._body_poses_port = self.DeclareAbstractInputPort(
            name="body_poses",
            model_value=plant.get_body_poses_output_port().Allocate(),
        )
        self._body_velocities_port = self.DeclareAbstractInputPort(
            name="body_spatial_velocities",
            model_value=(
                plant.get_body_spatial_velocities_output_port().Allocate()
            ),
        )
        self._point_port = self.DeclareVectorOutputPort(
            name="point",
            size=3,
            calc=self._CalcPoint,
            prerequisites_of_calc={
                self._body_poses_port.ticket(),
            },
        )
        self._velocity_port = self.DeclareVectorOutputPort(
            name="velocity",
            size=3,
            calc=self._CalcVelocity,
            prerequisites_of_calc={
                self._body_poses_port.ticket(),
                self._body_velocities_port.ticket(),
            },
        )

    def get_body_poses_input_port(self):
        return self._body_poses_port

    def get_body_spatial_velocities_input_port(self):
        return self._body_velocities_port

    def get_point_output_port(self):
        return self._point_port

    def get_velocity_output_port(self):
        return self._velocity_port

    def p_BO(self) -> np.ndarray:
        """The point in the body's frame, m."""
        return self._p_BO.copy()

    def _Motion(self, context):
        X_WB = self._body_poses_port.Eval(context)[self._index]
        V_WB = self._body_velocities_port.Eval(context)[self._index]
        return ObjectPointMotion(X_WB, V_WB, self._p_BO)

    def _CalcPoint(self, context, output: BasicVector):
        X_WB = self._body_poses_port.Eval(context)[self._index]
        output.SetFromVector(X_WB @ self._p_BO)

    def _CalcVelocity(self, context, output: BasicVector):
        output.SetFromVector(self._Motion(context)[1])

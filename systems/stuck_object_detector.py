"""StuckObjectDetector: notices that the task object will not move."""

import logging

import numpy as np
from pydrake.common.containers import namedview
from pydrake.common.value import Value
from pydrake.multibody.plant import ContactResults
from pydrake.systems.framework import BasicVector, LeafSystem

from incapability.systems.stuck_detection import (
    AddNoise,
    DetectorConfig,
    DetectorMemory,
    DetectorObservation,
    SensorNoise,
    UpdateDetector,
)

log = logging.getLogger(__name__)

# Order of the ``diagnostics`` output.
DIAGNOSTICS = ("contact_force", "lead", "object_speed", "object_motion")
# The diagnostics as a named vector: Diagnostics(x).lead, .object_speed, …
Diagnostics = namedview("Diagnostics", DIAGNOSTICS)


class StuckObjectDetector(LeafSystem):
    """Declares the task stuck from contact, tracking lead and object motion
    (rule: ``incapability.systems.stuck_detection``).

    .. pydrake_system::

        name: StuckObjectDetector
        input_ports:
        - contact_results
        - plant_state
        - commanded_state
        - object_point
        - object_velocity
        output_ports:
        - stuck
        - x_f
        - detection_time
        - diagnostics

    ``plant_state`` is the whole plant's state, ``commanded_state`` the
    robot's desired [q; v]; ``object_point`` and ``object_velocity`` the
    tracked point of the object (an ObjectPoint's outputs: the point that
    started at x_f), world frame. ``stuck`` is 1 while the task is stuck
    (latched until the object gives way); ``x_f`` the actual end-effector
    position at the detection (NaN before); ``detection_time`` NaN until
    detected; ``diagnostics`` holds DIAGNOSTICS. Point and hydroelastic
    contacts count.

    Args:
        robot_model: the robot's description bound to the simulated plant
            (its end-effector frame and gripper bodies are used).
        object_body: the task object's body (its contacts with the
            gripper count).
        x_f, x_d: the task's failure point and goal (for the direction).
        config: thresholds.
        noise: noise on what the detector measures (None: none).
    """

    def __init__(
        self,
        *,
        robot_model,
        object_body,
        x_f,
        x_d,
        config: DetectorConfig | None = None,
        noise: SensorNoise | None = None,
    ):
        LeafSystem.__init__(self)
        self._config = config or DetectorConfig()
        self._noise = noise or SensorNoise()
        plant = robot_model.plant
        robot = robot_model.instance
        self._plant = plant
        self._robot = robot
        self._context = plant.CreateDefaultContext()
        self._tool = robot_model.ee_frame
        self._object = object_body
        d = np.asarray(x_d, dtype=float) - np.asarray(x_f, dtype=float)
        self._direction = d / np.linalg.norm(d)
        self._x_d = np.asarray(x_d, dtype=float)
        self._gripper = {b.index() for b in robot_model.gripper_bodies}
        self._geometry_body = {}
        for index in list(self._gripper) + [object_body.index()]:
            for g in plant.GetCollisionGeometriesForBody(plant.get_body(index)):
                self._geometry_body[g] = index
        n_robot = plant.num_multibody_states(robot)

        self._contact_results_port = self.DeclareAbstractInputPort(
            name="contact_results", model_value=Value(ContactResults())
        )
        self._plant_state_port = self.DeclareVectorInputPort(
            name="plant_state", size=plant.num_multibody_states()
        )
        self._commanded_state_port = self.DeclareVectorInputPort(
            name="commanded_state", size=n_robot
        )
        self._object_point_port = self.DeclareVectorInputPort(
            name="object_point", size=3
        )
        self._object_velocity_port = self.DeclareVectorInputPort(
            name="object_velocity", size=3
        )
        self._memory_index = self.DeclareAbstractState(
            model_value=Value(DetectorMemory())
        )
        self.DeclarePeriodicUnrestrictedUpdateEvent(
            period_sec=self._config.period, offset_sec=0.0, update=self._Update
        )
        memory = {self.abstract_state_ticket(self._memory_index)}
        self._stuck_port = self.DeclareVectorOutputPort(
            name="stuck",
            size=1,
            calc=self._CalcStuck,
            prerequisites_of_calc=memory,
        )
        self._x_f_port = self.DeclareVectorOutputPort(
            name="x_f", size=3, calc=self._CalcXf, prerequisites_of_calc=memory
        )
        self._detection_time_port = self.DeclareVectorOutputPort(
            name="detection_time",
            size=1,
            calc=self._CalcDetectionTime,
            prerequisites_of_calc=memory,
        )
        self._diagnostics_port = self.DeclareVectorOutputPort(
            name="diagnostics",
            size=len(DIAGNOSTICS),
            calc=self._CalcDiagnostics,
            prerequisites_of_calc=memory,
        )

    def get_contact_results_input_port(self):
        return self._contact_results_port

    def get_plant_state_input_port(self):
        return self._plant_state_port

    def get_commanded_state_input_port(self):
        return self._commanded_state_port

    def get_object_point_input_port(self):
        return self._object_point_port

    def get_object_velocity_input_port(self):
        return self._object_velocity_port

    def get_stuck_output_port(self):
        return self._stuck_port

    def get_x_f_output_port(self):
        return self._x_f_port

    def get_detection_time_output_port(self):
        return self._detection_time_port

    def get_diagnostics_output_port(self):
        return self._diagnostics_port

    def diagnostic_names(self) -> tuple[str, ...]:
        """The names of the ``diagnostics`` output's entries."""
        return DIAGNOSTICS

    def config(self) -> DetectorConfig:
        return self._config

    def memory(self, context) -> DetectorMemory:
        """The detector's memory in ``context`` (read-only use)."""
        return context.get_abstract_state(self._memory_index).get_value()

    def _ContactForce(self, contact_results: ContactResults) -> float:
        return self._ContactForces(contact_results)[0]

    def _ContactForces(self, contact_results: ContactResults):
        """(total magnitude of the gripper–object contact forces, N; the
        gripper's net force on the object, world frame, N)."""
        total, f_W = 0.0, np.zeros(3)
        obj = self._object.index()
        for i in range(contact_results.num_point_pair_contacts()):
            info = contact_results.point_pair_contact_info(i)
            pair = {info.bodyA_index(), info.bodyB_index()}
            if obj in pair and pair & self._gripper:
                # contact_force() is the force on body B.
                f = np.asarray(info.contact_force())
                total += np.linalg.norm(f)
                f_W += f if info.bodyB_index() == obj else -f
        for i in range(contact_results.num_hydroelastic_contacts()):
            info = contact_results.hydroelastic_contact_info(i)
            surface = info.contact_surface()
            body_M = self._geometry_body.get(surface.id_M())
            body_N = self._geometry_body.get(surface.id_N())
            pair = {body_M, body_N}
            if obj in pair and pair & self._gripper:
                # F_Ac_W acts on the body of geometry M.
                f = np.asarray(info.F_Ac_W().translational())
                total += np.linalg.norm(f)
                f_W += f if body_M == obj else -f
        return float(total), f_W

    def Observe(self, context) -> DetectorObservation:
        """What the detector sees in ``context`` (inputs must be connected)."""
        plant, ctx = self._plant, self._context
        x = self._plant_state_port.Eval(context)
        plant.SetPositionsAndVelocities(ctx, x)
        p_WE = self._tool.CalcPoseInWorld(ctx).translation()
        p_WO = np.array(self._object_point_port.Eval(context))
        v_WO = np.array(self._object_velocity_port.Eval(context))
        n_q = plant.num_positions(self._robot)
        q_cmd = self._commanded_state_port.Eval(context)[:n_q]
        plant.SetPositions(ctx, self._robot, q_cmd)
        p_WE_cmd = self._tool.CalcPoseInWorld(ctx).translation()
        contact_force, f_W = self._ContactForces(
            self._contact_results_port.Eval(context)
        )
        return DetectorObservation(
            time=context.get_time(),
            contact_force=contact_force,
            push_force=float(f_W @ self._direction),
            p_WE=p_WE,
            p_WE_cmd=p_WE_cmd,
            direction=self._direction,
            x_d=self._x_d,
            p_WO=p_WO,
            object_speed=float(np.linalg.norm(v_WO)),
            v_WO=v_WO,
        )

    def _Update(self, context, state):
        memory = self.memory(context)
        index = int(round(context.get_time() / self._config.period))
        obs = AddNoise(self.Observe(context), self._noise, index)
        updated = UpdateDetector(memory, obs, self._config)
        if updated.stuck and not memory.stuck:
            log.info(updated.reason)
        state.get_mutable_abstract_state(self._memory_index).set_value(updated)

    def _CalcStuck(self, context, output: BasicVector):
        output.SetAtIndex(0, float(self.memory(context).stuck))

    def _CalcXf(self, context, output: BasicVector):
        x_f = self.memory(context).x_f
        output.SetFromVector(np.full(3, np.nan) if x_f is None else x_f)

    def _CalcDetectionTime(self, context, output: BasicVector):
        output.SetAtIndex(0, self.memory(context).detection_time)

    def _CalcDiagnostics(self, context, output: BasicVector):
        m = self.memory(context)
        values = Diagnostics.Zero()
        for name in DIAGNOSTICS:
            setattr(values, name, getattr(m, name))
        output.SetFromVector(values[:])

"""Lock: a latch that holds the task object's joint until it gives way.

The latch is a saturated spring-damper on the object's joint, applied
through an actuator on that joint (the plant's actuation input):

    τ = clip(−K (q − q_0) − D v, −τ_hold, τ_hold)   while engaged,
    τ = 0                                          once released,

so that a locked object stays put only as long as the robot pushes less
than the lock's holding strength τ_hold (``LockParameters.holding``), and
the lock releases at a give-way time or when its ``release`` input says so
(a Meshcat button in a live run, a test). Release is latched.

Why an explicit force and not Drake's joint locking or SAP's implicit PD:
joint locking and the PD gains of an actuator are fixed in the plant's
context and no System of the Diagram can change them during a run; an
explicit force is what a System can switch. Its stiffness is bounded by
the time step (ω dt ≤ 0.5 for the object's inertia about the joint), so
``LockParametersFor`` adds the reflected inertia of the latch mechanism
(``JointActuator`` rotor inertia, which SAP treats implicitly) where the
object alone is too light to carry the stiffness the holding strength needs.
"""

import dataclasses as dc
import math

import numpy as np
from pydrake.systems.framework import BasicVector, EventStatus, LeafSystem

from incapability.models import InputError

# The latch spring's natural frequency times the time step.
_OMEGA_DT = 0.5
# Its damping ratio.
_DAMPING_RATIO = 0.5


@dc.dataclass
class LockParameters:
    """The latch on one joint (units of the joint: m or rad)."""

    # Holding strength: the largest force or torque the latch resists.
    holding: float
    # Spring and damper of the engaged latch.
    stiffness: float
    damping: float
    # The position the latch holds.
    q_locked: float = 0.0
    # Whether the latch starts engaged (the incapable variant).
    engaged: bool = True
    # When it gives way by itself, s (None: never).
    give_way_time: float | None = None


def LockParametersFor(
    *,
    holding: float,
    deflection: float,
    inertia: float,
    time_step: float,
    engaged: bool,
    give_way_time: float | None = None,
) -> tuple[LockParameters, float]:
    """The latch that deflects by ``deflection`` under its holding
    strength: K = τ_hold / deflection. Returns (parameters, the mechanism's
    reflected inertia to add to the joint) such that ω dt ≤ 0.5 with
    ω² = K / (inertia + added)."""
    for name, value in (
        ("holding", holding),
        ("deflection", deflection),
        ("time_step", time_step),
    ):
        if not (math.isfinite(value) and value > 0):
            raise InputError(f"lock {name}: expected a finite value > 0")
    if give_way_time is not None and not (
        math.isfinite(give_way_time) and give_way_time >= 0
    ):
        raise InputError(
            f"give-way time: expected a finite time >= 0 s, got {give_way_time}"
        )
    K = holding / deflection
    needed = K * (time_step / _OMEGA_DT) ** 2
    added = max(0.0, needed - inertia)
    D = 2.0 * _DAMPING_RATIO * math.sqrt(K * (inertia + added))
    return (
        LockParameters(
            holding=holding,
            stiffness=K,
            damping=D,
            engaged=engaged,
            give_way_time=give_way_time,
        ),
        added,
    )


def LockForce(q: float, v: float, parameters: LockParameters) -> float:
    """The engaged latch's force or torque on the joint (see module)."""
    p = parameters
    tau = -p.stiffness * (q - p.q_locked) - p.damping * v
    return float(np.clip(tau, -p.holding, p.holding))


class Lock(LeafSystem):
    """The latch of the task object's joint (see the module docstring).

    .. pydrake_system::

        name: Lock
        input_ports:
        - joint_state
        - release (optional)
        output_ports:
        - actuation
        - engaged

    ``joint_state`` is the joint's [q, v]; ``release`` (leave it
    unconnected for none) releases the latch when above 0.5. ``actuation``
    is the latch's force on the joint's actuator; ``engaged`` is 1 while it
    holds. The release time is kept in discrete state (NaN until released).

    Args:
        parameters: the latch.
        period: how often ``release`` is read, s.
    """

    def __init__(self, *, parameters: LockParameters, period: float = 0.01):
        LeafSystem.__init__(self)
        self._parameters = parameters
        self._joint_state_port = self.DeclareVectorInputPort(
            name="joint_state", size=2
        )
        self._release_port = self.DeclareVectorInputPort(name="release", size=1)
        # [engaged, release time].
        self._state_index = self.DeclareDiscreteState(
            [1.0 if parameters.engaged else 0.0, math.nan]
        )
        self.DeclarePeriodicDiscreteUpdateEvent(
            period_sec=period, offset_sec=0.0, update=self._Update
        )
        self._actuation_port = self.DeclareVectorOutputPort(
            name="actuation",
            size=1,
            calc=self._CalcActuation,
            prerequisites_of_calc={
                self.time_ticket(),
                self.discrete_state_ticket(self._state_index),
                self._joint_state_port.ticket(),
            },
        )
        self._engaged_port = self.DeclareVectorOutputPort(
            name="engaged",
            size=1,
            calc=self._CalcEngaged,
            prerequisites_of_calc={
                self.time_ticket(),
                self.discrete_state_ticket(self._state_index),
            },
        )

    def get_joint_state_input_port(self):
        return self._joint_state_port

    def get_release_input_port(self):
        return self._release_port

    def get_actuation_output_port(self):
        return self._actuation_port

    def get_engaged_output_port(self):
        return self._engaged_port

    def parameters(self) -> LockParameters:
        return self._parameters

    def Engaged(self, context) -> bool:
        """Whether the latch holds at the context's time."""
        engaged = context.get_discrete_state(self._state_index).GetAtIndex(0)
        t = self._parameters.give_way_time
        return engaged > 0.5 and (t is None or context.get_time() < t)

    def ReleaseTime(self, context) -> float | None:
        """When the latch let go (None if it has not, or never held)."""
        recorded = context.get_discrete_state(self._state_index).GetAtIndex(1)
        if math.isfinite(recorded):
            return float(recorded)
        t = self._parameters.give_way_time
        if (
            self._parameters.engaged
            and t is not None
            and context.get_time() >= t
        ):
            return float(t)
        return None

    def _Update(self, context, discrete_state):
        engaged, released_at = context.get_discrete_state(
            self._state_index
        ).value()
        asked = (
            self._release_port.HasValue(context)
            and self._release_port.Eval(context)[0] > 0.5
        )
        if not (engaged > 0.5 and (asked or not self.Engaged(context))):
            # Unchanged: leaving the state unwritten keeps its dependents
            # cached.
            return EventStatus.DidNothing()
        released_at = self.ReleaseTime(context) or context.get_time()
        discrete_state.get_mutable_vector(self._state_index).SetFromVector(
            [0.0, released_at]
        )
        return EventStatus.Succeeded()

    def _CalcActuation(self, context, output: BasicVector):
        if not self.Engaged(context):
            output.SetAtIndex(0, 0.0)
            return
        q, v = self._joint_state_port.Eval(context)
        output.SetAtIndex(0, LockForce(q, v, self._parameters))

    def _CalcEngaged(self, context, output: BasicVector):
        output.SetAtIndex(0, 1.0 if self.Engaged(context) else 0.0)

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
from pydrake.common.value import Value
from pydrake.systems.framework import (
    BasicVector,
    Diagram,
    DiagramBuilder,
    EventStatus,
    InputPortIndex,
    LeafSystem,
)
from pydrake.systems.primitives import (
    ConstantVectorSource,
    MatrixGain,
    PortSwitch,
    Saturation,
)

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


class Lock(Diagram):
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

    The force is evaluated at every plant step by Drake's own systems (a
    gain [−K, −D] on the joint state, saturated at ±``holding``, through a
    PortSwitch to zero once released); the switch's selector comes from
    the LockLatch, evaluated only when its state changes (and, with a
    give-way time, when the time does).

    Args:
        parameters: the latch.
        period: how often ``release`` is read, s.
    """

    def __init__(self, *, parameters: LockParameters, period: float = 0.01):
        Diagram.__init__(self)
        if parameters.q_locked != 0.0:
            raise InputError(
                f"lock q_locked: expected 0 (the joint's zero), got "
                f"{parameters.q_locked}"
            )
        builder = DiagramBuilder()
        spring = builder.AddNamedSystem(
            "spring_damper",
            MatrixGain(
                np.array([[-parameters.stiffness, -parameters.damping]])
            ),
        )
        saturation = builder.AddNamedSystem(
            "saturation",
            Saturation([-parameters.holding], [parameters.holding]),
        )
        builder.Connect(spring.get_output_port(), saturation.get_input_port())
        released = builder.AddNamedSystem(
            "released", ConstantVectorSource([0.0])
        )
        switch = builder.AddNamedSystem("switch", PortSwitch(1))
        holding = switch.DeclareInputPort("engaged")
        zero = switch.DeclareInputPort("released")
        builder.Connect(saturation.get_output_port(), holding)
        builder.Connect(released.get_output_port(), zero)
        latch = builder.AddNamedSystem(
            "latch",
            LockLatch(
                parameters=parameters,
                period=period,
                selections=(holding.get_index(), zero.get_index()),
            ),
        )
        builder.Connect(
            latch.get_selector_output_port(),
            switch.get_port_selector_input_port(),
        )
        builder.ExportInput(spring.get_input_port(), "joint_state")
        builder.ExportInput(latch.get_release_input_port(), "release")
        builder.ExportOutput(switch.get_output_port(), "actuation")
        builder.ExportOutput(latch.get_engaged_output_port(), "engaged")
        builder.BuildInto(self)
        self._latch = latch
        self._joint_state_port = self.GetInputPort("joint_state")
        self._release_port = self.GetInputPort("release")
        self._actuation_port = self.GetOutputPort("actuation")
        self._engaged_port = self.GetOutputPort("engaged")

    def get_joint_state_input_port(self):
        return self._joint_state_port

    def get_release_input_port(self):
        return self._release_port

    def get_actuation_output_port(self):
        return self._actuation_port

    def get_engaged_output_port(self):
        return self._engaged_port

    def parameters(self) -> LockParameters:
        return self._latch.parameters()

    def latch(self) -> "LockLatch":
        return self._latch

    def Engaged(self, context) -> bool:
        """Whether the latch holds at the time of ``context`` (this
        system's context)."""
        return self._latch.Engaged(
            self.GetSubsystemContext(self._latch, context)
        )

    def ReleaseTime(self, context) -> float | None:
        """When the latch let go (None if it has not, or never held)."""
        return self._latch.ReleaseTime(
            self.GetSubsystemContext(self._latch, context)
        )


class LockLatch(LeafSystem):
    """The latch's switch: whether it holds (Lock's part that decides;
    Lock applies the force).

    .. pydrake_system::

        name: LockLatch
        input_ports:
        - release (optional)
        output_ports:
        - selector
        - engaged

    ``selector`` is the PortSwitch input to pass (``selections``: the
    force's while the latch holds, zero's once released); ``engaged``
    is 1 while it holds. State:
    [engaged, release time (NaN until released)], updated every
    ``period``.

    Args:
        parameters: the latch.
        period: how often ``release`` is read, s.
        selections: the selector's value while holding and once released.
    """

    def __init__(
        self,
        *,
        parameters: LockParameters,
        period: float = 0.01,
        selections: tuple[InputPortIndex, InputPortIndex],
    ):
        LeafSystem.__init__(self)
        self._selections = selections
        self._parameters = parameters
        self._release_port = self.DeclareVectorInputPort(name="release", size=1)
        # [engaged, release time].
        self._state_index = self.DeclareDiscreteState(
            [1.0 if parameters.engaged else 0.0, math.nan]
        )
        self.DeclarePeriodicDiscreteUpdateEvent(
            period_sec=period, offset_sec=0.0, update=self._Update
        )
        # Time matters only if the latch gives way by itself.
        prerequisites = {self.discrete_state_ticket(self._state_index)}
        if parameters.give_way_time is not None:
            prerequisites.add(self.time_ticket())
        self._selector_port = self.DeclareAbstractOutputPort(
            name="selector",
            alloc=lambda: Value(selections[0]),
            calc=self._CalcSelector,
            prerequisites_of_calc=prerequisites,
        )
        self._engaged_port = self.DeclareVectorOutputPort(
            name="engaged",
            size=1,
            calc=self._CalcEngaged,
            prerequisites_of_calc=prerequisites,
        )

    def get_release_input_port(self):
        return self._release_port

    def get_selector_output_port(self):
        return self._selector_port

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
        engaged = context.get_discrete_state(self._state_index).GetAtIndex(0)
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

    def _CalcSelector(self, context, output):
        output.set_value(self._selections[0 if self.Engaged(context) else 1])

    def _CalcEngaged(self, context, output: BasicVector):
        output.SetAtIndex(0, 1.0 if self.Engaged(context) else 0.0)

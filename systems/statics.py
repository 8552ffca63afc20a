"""Statics of the arm at one configuration: can it hold itself against
gravity within its effort limits (with its counterbalance), and how hard
can its end-effector push along a direction.

Pure functions on a RobotModel; used by ``tasks --strength``,
``robots check`` and the task checks. (The paper assumes the robot can
hold its pose at x_f: Sec. 3's attempt keeps the end-effector there.)
"""

import dataclasses as dc

import numpy as np
from pydrake.multibody.tree import JacobianWrtVariable


@dc.dataclass
class JointLoad:
    """What holding the arm still at q asks of one joint (N·m or N)."""

    joint: str
    # The torque that holds the joint against gravity, −τ_g,i.
    gravity: float
    # The part of it the counterbalance carries, s_i · (−τ_g,i).
    counterbalance: float
    # The rest, which the actuator must supply.
    actuator: float
    # The actuator's effort limit (inf: unlimited; 0: no actuator).
    effort_limit: float

    def holds(self) -> bool:
        return abs(self.actuator) <= self.effort_limit + 1e-9


@dc.dataclass
class StaticStrength:
    """The arm's statics at one configuration (see CalcStaticStrength)."""

    # Arm joints, then the torso joint, in that order.
    joints: list[JointLoad]
    # Largest static force of the end-effector along the direction, N,
    # while holding the arm; 0 when the arm cannot hold itself.
    max_force: float

    def holds(self) -> bool:
        """Whether the actuators (with the counterbalance) hold the arm."""
        return all(j.holds() for j in self.joints)

    def failing(self) -> list[JointLoad]:
        """The joints whose actuators cannot hold them."""
        return [j for j in self.joints if not j.holds()]

    def Describe(self) -> str:
        """One line: the force, or which joints cannot hold the arm."""
        if self.holds():
            return f"arm force toward x_d at x_f ≤ {self.max_force:.0f} N"
        return "the arm cannot hold itself at x_f: " + ", ".join(
            f"{j.joint} needs {abs(j.actuator):.1f} of "
            f"{j.effort_limit:g} (gravity {abs(j.gravity):.1f}"
            + (
                f", counterbalance carries {abs(j.counterbalance):.1f})"
                if j.counterbalance
                else ")"
            )
            for j in self.failing()
        )


def CalcStaticStrength(robot_model, context, q, direction) -> StaticStrength:
    """The statics of ``robot_model``'s arm at configuration ``q`` (plant
    order), pushing along ``direction`` (world frame).

    Holding still and pushing with force f along the unit vector d needs
    of each actuator τ_i = −(1 − s_i) τ_g,i + a_i f, with τ_g the
    generalized gravity force, s_i the counterbalance's share and
    a = Jᵀ d (J the end-effector's translational Jacobian). |τ_i| ≤ τ_max,i
    bounds f by (τ_max,i + sgn(a_i)(1 − s_i) τ_g,i) / |a_i| over the arm
    joints; the base and torso are taken as strong enough to push (the
    torso must still hold itself). A joint with no actuator has τ_max = 0.
    """
    plant = robot_model.plant
    plant.SetPositions(context, q)
    d = np.asarray(direction, dtype=float)
    d = d / np.linalg.norm(d)
    tau_g = plant.CalcGravityGeneralizedForces(context)
    J = plant.CalcJacobianTranslationalVelocity(
        context,
        JacobianWrtVariable.kV,
        robot_model.ee_frame,
        np.zeros(3),
        plant.world_frame(),
        plant.world_frame(),
    )
    a = J.T @ d
    # A joint that an actuator drives has its limit (inf: unlimited); one
    # that none drives, 0.
    effort = robot_model.EffortLimits()
    actuated = {j.velocity_start() for j, _ in robot_model.ActuatedJoints()}
    config = robot_model.config
    names = list(config.arm_joints) + (
        [config.torso_joint] if config.torso_joint else []
    )
    loads, f = [], np.inf
    for name in names:
        joint = plant.GetJointByName(name, robot_model.instance)
        i = joint.velocity_start()
        s = robot_model.counterbalance[i]
        limit = effort[i] if i in actuated else 0.0
        loads.append(
            JointLoad(
                joint=name,
                gravity=float(-tau_g[i]),
                counterbalance=float(-s * tau_g[i]),
                actuator=float(-(1 - s) * tau_g[i]),
                effort_limit=float(limit),
            )
        )
        if name == config.torso_joint or abs(a[i]) < 1e-12:
            continue
        bound = (limit + np.sign(a[i]) * (1 - s) * tau_g[i]) / abs(a[i])
        f = min(f, bound)
    strength = StaticStrength(joints=loads, max_force=float(max(f, 0.0)))
    if not strength.holds():
        strength.max_force = 0.0
    return strength

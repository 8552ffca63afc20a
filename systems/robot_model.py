"""A robot description bound to a MultibodyPlant: frames and joint indices.

``AddRobot`` parses the model a ``RobotConfig`` names and adds the frames it
defines (an end-effector or body point given as body + offset);
``RobotModel`` then resolves, on the finalized plant, everything the method
needs by index: the end-effector frame, the body-point frames, the base, arm,
torso and gripper positions, the continuous joints, and which joint each
actuator drives (from the plant's own actuator list, never by name). Every
name the description gives is checked here, and a wrong one is a
RobotConfigError naming the file and the field.
"""

import dataclasses as dc
import logging
from pathlib import Path
from xml.etree import ElementTree

import numpy as np
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import (
    FixedOffsetFrame,
    JointActuatorIndex,
    ModelInstanceIndex,
)

from incapability.models import PackageXml
from incapability.models.grasp import GripperJointPositions
from incapability.models.meshes import MeshError
from incapability.models.model_files import ModelFiles, PackageHint
from incapability.models.robot import (
    FollowMimics,
    FrameSpec,
    RobotConfig,
    RobotConfigError,
)

log = logging.getLogger(__name__)

# Names of the frames AddRobot adds for FrameSpecs given by body + offset.
_ADDED_FRAME = "incapability_{}"


def _Where(config: RobotConfig) -> str:
    return config.source_file or f"robot {config.name!r}"


def _Fail(config: RobotConfig, field: str, message: str):
    raise RobotConfigError(f"{_Where(config)}: field '{field}': {message}")


def MakeRobotParser(plant: MultibodyPlant, config: RobotConfig) -> Parser:
    """A parser that resolves ``package://incapability/`` and the packages
    the robot description names."""
    parser = Parser(plant)
    package_map = parser.package_map()
    package_map.AddPackageXml(PackageXml())
    for i, path in enumerate(config.package_xmls):
        try:
            package_map.AddPackageXml(path)
        except RuntimeError as e:
            _Fail(config, f"package_xmls[{i}]", f"{path}: {e}")
    for name, folder in config.packages.items():
        # A name the map already knows (pydrake's own remote drake_models,
        # or incapability) is replaced: the description's folder wins, and
        # nothing is downloaded for it.
        if package_map.Contains(name):
            try:
                package_map.Remove(name)
            except RuntimeError as e:
                _Fail(
                    config,
                    f"packages.{name}",
                    f"pydrake already knows a package {name!r} and it "
                    f"cannot be replaced by {folder}: {e}; rename the "
                    "package in the model file",
                )
            log.info("package %r: %s replaces pydrake's own", name, folder)
        try:
            package_map.Add(name, folder)
        except RuntimeError as e:
            _Fail(config, f"packages.{name}", f"{folder}: {e}")
    return parser


def RobotPackageMap(config: RobotConfig):
    """The package map the robot's models are parsed with (MakeRobotParser's,
    on a plant of its own)."""
    return MakeRobotParser(MultibodyPlant(0.0), config).package_map()


def RobotModelFile(config: RobotConfig, package_map=None) -> str:
    """The path of the description's ``model`` (a path, or a package://
    URL resolved with its packages: ``package_map`` or RobotPackageMap's)."""
    if not config.model.startswith("package://"):
        return config.model
    if package_map is None:
        package_map = RobotPackageMap(config)
    try:
        return package_map.ResolveUrl(config.model)
    except RuntimeError as e:
        _Fail(config, "model", f"{config.model} does not resolve: {e}")


def ModelMeshes(config: RobotConfig, package_map=None) -> list:
    """The meshes of the description's model file and of every file it
    includes (MeshReference, each with its file), leaving out what cannot
    be read (the model's parse then says why)."""
    try:
        if package_map is None:
            package_map = RobotPackageMap(config)
        path = RobotModelFile(config, package_map)
        files = ModelFiles(path, package_map, strict=False)
    except (MeshError, RobotConfigError):
        return []
    return [r for f in files for r in f.Meshes()]


def ConvertHint(config: RobotConfig) -> str:
    """The command that writes a copy of the description with OBJ meshes."""
    where = config.source_file or "ROBOT.yaml"
    return f"`incapability robots convert {where} --out DIR` writes a copy"


def MeshAdvice(config: RobotConfig, package_map) -> str:
    """Why the model's meshes keep it from loading, and the fix, when they
    do (collision meshes Drake does not read: models/meshes.py); else ""."""
    unread = [
        r.Problem()
        for r in ModelMeshes(config, package_map)
        if r.role == "collision" and r.Problem()
    ]
    if not unread:
        return ""
    return (
        f"; {len(unread)} collision mesh(es) Drake does not read, the first: "
        f"{unread[0]}; {ConvertHint(config)} of the description with OBJ "
        "meshes"
    )


def AddRobotModelFile(
    plant: MultibodyPlant, config: RobotConfig
) -> list[ModelInstanceIndex]:
    """Adds the model instances of the description's ``model`` (a path or a
    ``package://`` URL, resolved with its packages) to an unfinalized
    plant, as the file declares them; errors name the field (and, for
    meshes Drake does not read, ``robots convert``)."""
    parser = MakeRobotParser(plant, config)
    path = RobotModelFile(config, parser.package_map())
    try:
        return parser.AddModels(path)
    except RuntimeError as e:
        advice = PackageHint(str(e)) + MeshAdvice(config, parser.package_map())
        _Fail(config, "model", f"{config.model} does not load: {e}{advice}")


def AddRobot(plant: MultibodyPlant, config: RobotConfig) -> ModelInstanceIndex:
    """Adds the robot's model and the frames its description defines to an
    unfinalized plant; returns the robot's model instance."""
    instances = AddRobotModelFile(plant, config)
    if config.model_instance:
        named = [
            i
            for i in instances
            if plant.GetModelInstanceName(i) == config.model_instance
        ]
        if not named:
            _Fail(
                config,
                "model_instance",
                f"no model instance "
                f"{config.model_instance!r}; the file has "
                f"{[plant.GetModelInstanceName(i) for i in instances]}",
            )
        robot = named[0]
    elif len(instances) == 1:
        robot = instances[0]
    else:
        _Fail(
            config,
            "model_instance",
            f"the file has several models "
            f"{[plant.GetModelInstanceName(i) for i in instances]}; name one",
        )
    specs = {"end_effector": ("ee", config.end_effector)}
    for name, spec in config.body_points.items():
        specs[f"body_points.{name}"] = (name, spec)
    for field, (name, spec) in specs.items():
        if not spec.body:
            continue
        if not plant.HasBodyNamed(spec.body, robot):
            _Fail(
                config,
                f"{field}.body",
                f"no body {spec.body!r} in {config.model}",
            )
        plant.AddFrame(
            FixedOffsetFrame(
                _ADDED_FRAME.format(name),
                plant.GetBodyByName(spec.body, robot).body_frame(),
                RigidTransform(RollPitchYaw(spec.rpy), spec.xyz),
            )
        )
    _MountRoot(plant, robot, config)
    _OverrideLimits(plant, robot, config)
    return robot


def RootBodies(plant: MultibodyPlant, robot) -> list:
    """The robot's bodies that no joint of the (unfinalized) plant moves:
    each becomes a free body at Finalize unless something welds it."""
    children = {
        plant.get_joint(i).child_body().index() for i in plant.GetJointIndices()
    }
    return [
        plant.get_body(i)
        for i in plant.GetBodyIndices(robot)
        if i not in children
    ]


def _MountRoot(plant: MultibodyPlant, robot, config: RobotConfig):
    """Welds the root to the world at base.mount; a fixed base whose root
    would float without one is an error naming the field."""
    mount = config.base.mount
    roots = RootBodies(plant, robot)
    if mount is None:
        if roots and config.base.type == "none":
            _Fail(
                config,
                "base.mount",
                f"base.type is 'none' but no joint of {config.model} holds "
                f"{', '.join(repr(b.name()) for b in roots)} to the world "
                "(it would float); give the pose where the robot is "
                "mounted, e.g. base: {type: none, mount: {xyz: [0, 0, "
                "0.7], rpy: [0, 0, 0]}}",
            )
        if roots:
            _Fail(
                config,
                "base.joints",
                f"the base joints do not hold "
                f"{', '.join(repr(b.name()) for b in roots)} to the world "
                f"in {config.model} (it would float)",
            )
        return
    if mount.body:
        named = [b for b in roots if b.name() == mount.body]
        if not named:
            if plant.HasBodyNamed(mount.body, robot):
                why = "a joint of the model already holds it"
            else:
                why = "there is no such body"
            _Fail(
                config,
                "base.mount.body",
                f"cannot weld {mount.body!r} to the world: {why}; the "
                f"model's free root bodies: "
                f"{', '.join(b.name() for b in roots) or 'none'}",
            )
        root = named[0]
    elif len(roots) == 1:
        root = roots[0]
    elif not roots:
        _Fail(
            config,
            "base.mount",
            f"{config.model} already fixes its root to the world; remove "
            "the mount (or the file's joint to the world)",
        )
    else:
        _Fail(
            config,
            "base.mount.body",
            f"{config.model} has several free root bodies "
            f"({', '.join(b.name() for b in roots)}); name the one to weld",
        )
    plant.WeldFrames(
        plant.world_frame(),
        root.body_frame(),
        RigidTransform(RollPitchYaw(mount.rpy), mount.xyz),
    )


def _Actuators(plant: MultibodyPlant, robot) -> dict:
    """Joint name -> the robot's actuator driving it (unfinalized plant:
    GetJointActuatorIndices is empty before Finalize)."""
    out = {}
    for i in range(plant.num_actuators()):
        actuator = plant.get_joint_actuator(JointActuatorIndex(i))
        if actuator.model_instance() == robot:
            out[actuator.joint().name()] = actuator
    return out


def _OverrideLimits(plant: MultibodyPlant, robot, config: RobotConfig):
    """The description's effort and velocity limits over the model file's;
    an unlimited base actuator gets base.effort."""
    actuators = _Actuators(plant, robot)
    if config.base.type == "joints":
        for name, limit in zip(
            config.base.joints, config.base.effort, strict=False
        ):
            actuator = actuators.get(name)
            if actuator is not None and not np.isfinite(
                actuator.effort_limit()
            ):
                actuator.set_effort_limit(limit)
    for name, limit in config.effort_limits.items():
        field = f"effort_limits.{name}"
        if not plant.HasJointNamed(name, robot):
            _Fail(config, field, f"no joint {name!r} in {config.model}")
        if name not in actuators:
            _Fail(
                config,
                field,
                f"no actuator drives {name!r} in {config.model} (a "
                "URDF joint needs a <transmission>)",
            )
        actuators[name].set_effort_limit(limit)
    for name, limit in config.velocity_limits.items():
        field = f"velocity_limits.{name}"
        if not plant.HasJointNamed(name, robot):
            _Fail(config, field, f"no joint {name!r} in {config.model}")
        joint = plant.GetJointByName(name, robot)
        n = joint.num_velocities()
        joint.set_velocity_limits(np.full(n, -limit), np.full(n, limit))


@dc.dataclass
class Coupler:
    """A mimic joint: q[follower] = ratio · q[driver] + offset."""

    follower: int
    driver: int
    ratio: float
    offset: float


class RobotModel:
    """A RobotConfig resolved on a finalized plant (see module docstring).

    Position and velocity indices are into the *whole* plant's q and v.
    """

    def __init__(self, plant: MultibodyPlant, robot, config: RobotConfig):
        self.plant = plant
        self.instance = robot
        self.config = config
        self.ee_frame = self._Frame("end_effector", "ee", config.end_effector)
        self.body_point_frames = {
            name: self._Frame(f"body_points.{name}", name, spec)
            for name, spec in config.body_points.items()
        }
        base = self._BaseJoints()
        self._base_joints = base
        self.base_positions = _Positions(base)
        self.base_velocities = _Velocities(base)
        arm = [self._OneDof("arm_joints", j) for j in config.arm_joints]
        self.arm_positions = _Positions(arm)
        self.torso_position = (
            None
            if not config.torso_joint
            else _Positions([self._OneDof("torso_joint", config.torso_joint)])[
                0
            ]
        )
        self._BindGripper()
        # The tables that name joints and bodies: each name must exist.
        for table in ("held_positions", "start_positions", "gains"):
            for name in getattr(config, table):
                self._Joint(f"{table}.{name}", name)
        for i, group in enumerate(config.collision_filter_groups):
            for b in group:
                self._Body(f"collision_filter_groups[{i}]", b)
        self.couplers = [
            Coupler(
                follower=self._OneDof("model (mimic)", f).position_start(),
                driver=self._OneDof("model (mimic)", d).position_start(),
                ratio=ratio,
                offset=offset,
            )
            for f, d, ratio, offset in ReadMimics(
                config.model, RobotPackageMap(config)
            )
            if plant.HasJointNamed(f, robot)
        ]
        self.robot_joints = [
            plant.get_joint(i)
            for i in plant.GetJointIndices(robot)
            if plant.get_joint(i).num_positions() > 0
        ]
        # The share of the robot's own gravity a counterbalance carries,
        # per velocity of the plant (0 where none).
        self.counterbalance = np.zeros(plant.num_velocities())
        for name, share in config.counterbalance.items():
            joint = self._OneDof(f"counterbalance.{name}", name)
            self.counterbalance[joint.velocity_start()] = share
        # Revolute joints without limits (URDF "continuous"), per position.
        self.continuous = np.zeros(plant.num_positions(), dtype=bool)
        for j in self.robot_joints:
            if _IsContinuous(j):
                self.continuous[j.position_start()] = True

    def _BaseJoints(self) -> list:
        """The base's joints, checked against ``base.type``."""
        config = self.config
        base = [self._Joint("base.joints", j) for j in config.base.joints]
        if config.base.type == "planar":
            if base[0].num_positions() != 3:
                _Fail(
                    config,
                    "base.joints",
                    f"{base[0].name()!r} is not a PlanarJoint",
                )
        elif config.base.type == "joints":
            for j in base:
                if j.num_positions() != 1:
                    _Fail(
                        config,
                        "base.joints",
                        f"{j.name()!r} has "
                        f"{j.num_positions()} positions, expected 1",
                    )
        return base

    def _BindGripper(self):
        """The gripper's driving joints and bodies; its open, closed and
        squeeze values checked against the joints' limits."""
        config = self.config
        fingers = [
            self._OneDof("gripper.joints", j) for j in config.gripper.joints
        ]
        self.gripper_positions = _Positions(fingers)
        self._joint_of_position = {
            j.position_start(): j.index() for j in fingers
        }
        for field in ("open", "closed", "squeeze"):
            value = getattr(config.gripper, field)
            problem = self.GripperValueProblem(
                value, command=field == "squeeze"
            )
            if problem:
                _Fail(config, f"gripper.{field}", problem)
        self.gripper_bodies = [
            self._Body(f"gripper.bodies[{i}]", b)
            for i, b in enumerate(config.gripper.bodies)
        ]

    def GripperValueProblem(self, value: float, *, command: bool) -> str:
        """Why ``value`` is not a valid gripper value ("" if it is): each
        driving joint's position (offset + sign · value, GripperSpec.signs
        and .offsets) must lie within its limits; a command (a squeeze) may
        lie beyond them by at most one stroke, since the PD then presses
        the fingers with stiffness × overshoot."""
        if not np.isfinite(value):
            return f"{value} is not a finite gripper value"
        positions = GripperJointPositions(self.config.gripper, value)
        for i, q in zip(self.gripper_positions, positions, strict=True):
            lo = self.plant.GetPositionLowerLimits()[i]
            hi = self.plant.GetPositionUpperLimits()[i]
            margin = (hi - lo) if command and np.isfinite(hi - lo) else 0.0
            if not lo - margin - 1e-9 <= q <= hi + margin + 1e-9:
                name = self.plant.get_joint(self._joint_of_position[i]).name()
                what = "a command within one stroke of" if command else "within"
                return (
                    f"{value} puts {name!r} at {q}, not {what} its limits "
                    f"[{lo}, {hi}] (the model's units)"
                )
        return ""

    # -- name resolution, each failing with the field named -------------
    def _Frame(self, field, name, spec: FrameSpec):
        plant, robot = self.plant, self.instance
        frame = spec.frame or _ADDED_FRAME.format(name)
        if not plant.HasFrameNamed(frame, robot):
            _Fail(
                self.config,
                f"{field}.frame",
                f"no frame {frame!r} in {self.config.model}",
            )
        return plant.GetFrameByName(frame, robot)

    def _Joint(self, field, name):
        if not self.plant.HasJointNamed(name, self.instance):
            valid = sorted(
                self.plant.get_joint(i).name()
                for i in self.plant.GetJointIndices(self.instance)
                if self.plant.get_joint(i).num_positions() > 0
            )
            _Fail(
                self.config,
                field,
                f"no joint {name!r} in "
                f"{self.config.model}; joints: {', '.join(valid)}",
            )
        return self.plant.GetJointByName(name, self.instance)

    def _OneDof(self, field, name):
        joint = self._Joint(field, name)
        if joint.num_positions() != 1:
            _Fail(
                self.config,
                field,
                f"{name!r} has {joint.num_positions()} positions, expected 1",
            )
        return joint

    def _Body(self, field, name):
        if not self.plant.HasBodyNamed(name, self.instance):
            _Fail(
                self.config, field, f"no body {name!r} in {self.config.model}"
            )
        return self.plant.GetBodyByName(name, self.instance)

    # -- what the method asks of a robot --------------------------------
    def PointPaths(self, positions, names=None) -> dict:
        """World positions of the body points and the end-effector ("ee")
        over configurations (rows of the plant's q): {name: (N, 3)}."""
        frames = self.frames()
        names = list(frames) if names is None else list(names)
        context = self.plant.CreateDefaultContext()
        paths = {b: [] for b in names}
        for q in positions:
            self.plant.SetPositions(context, q)
            for b in names:
                paths[b].append(
                    frames[b].CalcPoseInWorld(context).translation()
                )
        return {b: np.array(p).reshape(-1, 3) for b, p in paths.items()}

    def LogFields(self) -> dict:
        """What a plan or log file records of the robot, so that a reader
        can rebuild it (see README, the plan and log schemas)."""
        return {
            "robot": self.config.name,
            "robot_file": self.config.source_file,
            "model_file": self.config.model,
            "package_xmls": [PackageXml(), *self.config.package_xmls],
            "position_names": list(
                self.plant.GetPositionNames(
                    self.instance, add_model_instance_prefix=True
                )
            ),
            "ee_frame": self.ee_frame.name(),
            "body_frames": {
                b: f.name() for b, f in self.body_point_frames.items()
            },
        }

    def ActuatedJoints(self) -> list:
        """(joint, actuator) pairs of the robot, from the plant's own
        actuator list (actuator names need not match joint names)."""
        out = []
        for i in self.plant.GetJointActuatorIndices(self.instance):
            actuator = self.plant.get_joint_actuator(i)
            out.append((actuator.joint(), actuator))
        return out

    def UnlistedJoints(self) -> list:
        """The robot's joints with positions that the description gives
        no role or held position (they are held at their default: mid-range,
        or 0 within the limits); a description should list each."""
        c = self.config
        listed = (
            set(c.base.joints)
            | set(c.arm_joints)
            | set(c.gripper.joints)
            | set(c.held_positions)
            | {c.torso_joint}
        )
        followers = {f.follower for f in self.couplers}
        return [
            j
            for j in self.robot_joints
            if j.name() not in listed and j.position_start() not in followers
        ]

    def CounterbalanceForce(self, context) -> np.ndarray:
        """The counterbalance's generalized force at the context's q, per
        velocity of the plant: τ_cb = −s ⊙ τ_g(q), s the carried shares
        (RobotConfig.counterbalance) and τ_g the robot's own gravity
        (no payload; the plant should be the robot alone)."""
        if not self.counterbalance.any():
            return np.zeros(self.plant.num_velocities())
        tau_g = self.plant.CalcGravityGeneralizedForces(context)
        return -self.counterbalance * tau_g

    def EffortLimits(self) -> np.ndarray:
        """Effort limit per velocity of the plant (inf where no actuator
        of the robot drives it)."""
        effort = np.full(self.plant.num_velocities(), np.inf)
        for joint, actuator in self.ActuatedJoints():
            effort[joint.velocity_start()] = actuator.effort_limit()
        return effort

    def frames(self) -> dict:
        """Body-point frames then the end-effector's, as {name: frame};
        the end-effector is "ee"."""
        return {**self.body_point_frames, "ee": self.ee_frame}

    def body_point_names(self) -> list[str]:
        return list(self.body_point_frames)

    def has_base(self) -> bool:
        return len(self.base_positions) > 0

    def BaseBodies(self) -> list:
        """The bodies that move with the base alone: the last base joint's
        child and every body welded to it (empty without a base)."""
        joints = self._base_joints
        if not joints:
            return []
        parents = {j.parent_body().index() for j in joints}
        (last,) = [j for j in joints if j.child_body().index() not in parents]
        return list(self.plant.GetBodiesWeldedTo(last.child_body()))

    def FreeMask(self, *, base: bool) -> np.ndarray:
        """Mask over the plant's q of what a motion may change: the arm, and
        the base when ``base``. The torso and the gripper keep their values
        (the paper moves neither)."""
        free = np.zeros(self.plant.num_positions(), dtype=bool)
        free[self.arm_positions] = True
        if base:
            free[self.base_positions] = True
        return free

    def SetGripper(self, q: np.ndarray, value: float) -> np.ndarray:
        """q (plant order) with the gripper at ``value``: each driving joint
        at offset + sign · value (GripperSpec.signs, .offsets), mimic joints
        following."""
        q = np.array(q, dtype=float)
        q[self.gripper_positions] = GripperJointPositions(
            self.config.gripper, value
        )
        return self.FollowMimics(q)

    def FollowMimics(self, q: np.ndarray) -> np.ndarray:
        """q (plant order) with each mimic joint where its driver puts it
        (models.robot.FollowMimics of the couplers)."""
        return FollowMimics(
            q,
            [(c.follower, c.driver, c.ratio, c.offset) for c in self.couplers],
        )

    def Unwrap(self, q: np.ndarray, q_reference: np.ndarray) -> np.ndarray:
        """q with each continuous joint moved by a multiple of 2π to lie
        within π of q_reference (so that no motion swings a full turn)."""
        q = np.array(q, dtype=float)
        c = self.continuous
        q[c] -= 2 * np.pi * np.round((q[c] - q_reference[c]) / (2 * np.pi))
        return q


def _IsContinuous(joint) -> bool:
    return (
        joint.num_positions() == 1
        and joint.num_velocities() == 1
        and joint.type_name() == "revolute"
        and not np.isfinite(joint.position_lower_limits()[0])
        and not np.isfinite(joint.position_upper_limits()[0])
    )


def MakeRobotOnlyModel(config: RobotConfig) -> RobotModel:
    """The robot alone in a finalized continuous plant (for a controller's
    model of itself, or for kinematics of logged robot positions: its q is
    the robot's q)."""
    plant = MultibodyPlant(0.0)
    robot = AddRobot(plant, config)
    plant.Finalize()
    return RobotModel(plant, robot, config)


def _Positions(joints) -> np.ndarray:
    out = []
    for j in joints:
        out.extend(
            range(j.position_start(), j.position_start() + j.num_positions())
        )
    return np.array(out, dtype=int)


def _Velocities(joints) -> np.ndarray:
    out = []
    for j in joints:
        out.extend(
            range(j.velocity_start(), j.velocity_start() + j.num_velocities())
        )
    return np.array(out, dtype=int)


def ReadMimics(
    model_file: str, package_map=None
) -> list[tuple[str, str, float, float]]:
    """(follower, driver, ratio, offset) joint names of the mimic joints of a
    model file and of every file it includes: URDF ``<mimic joint=
    multiplier= offset=>`` and SDFormat ``<drake:mimic joint= multiplier=
    offset=>``, in the file itself and in the files its ``<include><uri>``s
    name (a wrapper SDFormat that mounts a published URDF declares none
    itself). ``package://`` and ``model://`` URLs are resolved with
    ``package_map`` (a pydrake PackageMap; the robot's parser's), relative
    URIs against the including file's folder. (Drake makes the mimics
    coupler constraints on discrete SAP plants, and pydrake does not expose
    the constraints' specs, so the files are read here.) A file that cannot
    be read adds nothing: the parser has already loaded it, or named it."""
    out = []
    for path in _ModelFiles(model_file, package_map):
        try:
            root = ElementTree.parse(path).getroot()
        except (ElementTree.ParseError, OSError):
            continue
        for joint in root.iter("joint"):
            for mimic in joint.iter():
                tag = mimic.tag.rsplit("}", 1)[-1]
                if tag != "mimic" or "joint" not in mimic.attrib:
                    continue
                out.append(
                    (
                        joint.attrib.get("name", ""),
                        mimic.attrib["joint"],
                        float(mimic.attrib.get("multiplier", 1.0)),
                        float(mimic.attrib.get("offset", 0.0)),
                    )
                )
    return out


def _ModelFiles(model_file: str, package_map) -> list[str]:
    """``model_file`` (resolved) and, depth first, every file its
    SDFormat ``<include><uri>``s name, each once (an include cycle, which
    the parser refuses anyway, ends here too)."""
    seen, order = set(), []

    def Visit(url: str, folder: Path | None):
        path = _ResolveModelUrl(url, folder, package_map)
        if path is None or path in seen:
            return
        seen.add(path)
        order.append(str(path))
        try:
            root = ElementTree.parse(path).getroot()
        except (ElementTree.ParseError, OSError):
            return
        for include in root.iter("include"):
            uri = include.findtext("uri")
            if uri:
                Visit(uri.strip(), path.parent)

    Visit(model_file, None)
    return order


def _ResolveModelUrl(url: str, folder, package_map) -> Path | None:
    """The file a model URI names, or None when it cannot be resolved
    here (an unknown package; the parser reports those)."""
    if url.startswith(("package://", "model://")):
        if package_map is None:
            return None
        try:
            url = package_map.ResolveUrl("package://" + url.split("://", 1)[1])
        except RuntimeError:
            return None
    elif url.startswith("file://"):
        url = url[len("file://") :]
    path = Path(url)
    if not path.is_absolute() and folder is not None:
        path = folder / path
    # A folder (SDFormat's model:// of a model directory): its model.sdf.
    if path.is_dir():
        path = path / "model.sdf"
    return path.resolve()


@dc.dataclass
class BodyPair:
    """Two bodies and the signed distance between their collision
    geometries, m (negative: they overlap)."""

    body_a: str
    body_b: str
    distance: float

    def __str__(self) -> str:
        if abs(self.distance) < 5e-5:
            return f"{self.body_a} ↔ {self.body_b} (touching)"
        what = "overlap by" if self.distance < 0 else "apart by"
        return (
            f"{self.body_a} ↔ {self.body_b} ({what} "
            f"{1000 * abs(self.distance):.1f} mm)"
        )


def _BodyName(plant, inspector, geometry_id) -> str:
    body = plant.GetBodyFromFrameId(inspector.GetFrameId(geometry_id))
    if body is None:
        return inspector.GetName(geometry_id)
    instance = plant.GetModelInstanceName(body.model_instance())
    return f"{instance}::{body.name()}"


def CollidingPairs(
    plant, plant_context, *, max_distance: float = 0.0, instance=None
) -> list[BodyPair]:
    """The unfiltered pairs of bodies whose collision geometries are
    closer than ``max_distance`` at the context's configuration (nearest
    first), one entry per body pair; with ``instance``, only pairs with a
    body of that model instance. The plant must be connected to a
    SceneGraph."""
    query = plant.get_geometry_query_input_port().Eval(plant_context)
    inspector = query.inspector()
    try:
        results = query.ComputeSignedDistancePairwiseClosestPoints(max_distance)
        pairs = [(r.id_A, r.id_B, r.distance) for r in results]
    except RuntimeError:
        # Shapes without signed distance: penetrations only.
        pairs = [
            (p.id_A, p.id_B, -p.depth)
            for p in query.ComputePointPairPenetration()
        ]
    best = {}
    for id_a, id_b, distance in pairs:
        if instance is not None:
            bodies = [
                plant.GetBodyFromFrameId(inspector.GetFrameId(i))
                for i in (id_a, id_b)
            ]
            if not any(
                b is not None and b.model_instance() == instance for b in bodies
            ):
                continue
        key = tuple(
            sorted(
                (
                    _BodyName(plant, inspector, id_a),
                    _BodyName(plant, inspector, id_b),
                )
            )
        )
        if key not in best or distance < best[key]:
            best[key] = distance
    return sorted(
        (BodyPair(a, b, float(d)) for (a, b), d in best.items()),
        key=lambda p: p.distance,
    )


def AdjacentOverlaps(plant, plant_context, instance) -> list[BodyPair]:
    """The pairs of the robot's bodies joined by a joint whose collision
    geometries overlap at the context's configuration (Drake filters such
    pairs, so they never count as collisions; a link without collision
    geometry between two overlapping ones is not such a pair)."""
    query = plant.get_geometry_query_input_port().Eval(plant_context)
    out = []
    for i in plant.GetJointIndices(instance):
        joint = plant.get_joint(i)
        parent = plant.GetCollisionGeometriesForBody(joint.parent_body())
        child = plant.GetCollisionGeometriesForBody(joint.child_body())
        distance = np.inf
        for a in parent:
            for b in child:
                try:
                    r = query.ComputeSignedDistancePairClosestPoints(a, b)
                except RuntimeError:
                    continue
                distance = min(distance, r.distance)
        if distance < 0:
            out.append(
                BodyPair(
                    joint.parent_body().name(),
                    joint.child_body().name(),
                    float(distance),
                )
            )
    return out

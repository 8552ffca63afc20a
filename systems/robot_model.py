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
from xml.etree import ElementTree

import numpy as np
from pydrake.math import RigidTransform, RollPitchYaw
from pydrake.multibody.parsing import Parser
from pydrake.multibody.plant import MultibodyPlant
from pydrake.multibody.tree import FixedOffsetFrame, ModelInstanceIndex

from incapability.models import PackageXml
from incapability.models.robot import FrameSpec, RobotConfig, RobotConfigError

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
        if package_map.Contains(name):
            continue
        try:
            package_map.Add(name, folder)
        except RuntimeError as e:
            _Fail(config, f"packages.{name}", f"{folder}: {e}")
    return parser


def AddRobot(plant: MultibodyPlant, config: RobotConfig) -> ModelInstanceIndex:
    """Adds the robot's model and the frames its description defines to an
    unfinalized plant; returns the robot's model instance."""
    parser = MakeRobotParser(plant, config)
    try:
        instances = parser.AddModels(config.model)
    except RuntimeError as e:
        _Fail(config, "model", f"{config.model} does not load: {e}")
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
    return robot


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
            for f, d, ratio, offset in ReadMimics(config.model)
            if plant.HasJointNamed(f, robot)
        ]
        self.robot_joints = [
            plant.get_joint(i)
            for i in plant.GetJointIndices(robot)
            if plant.get_joint(i).num_positions() > 0
        ]
        self.continuous = np.zeros(plant.num_positions(), dtype=bool)
        for j in self.robot_joints:
            if j.num_positions() == 1 and j.num_velocities() == 1:
                if (
                    not np.isfinite(j.position_lower_limits()[0])
                    and not (np.isfinite(j.position_upper_limits()[0]))
                    and j.type_name() == "revolute"
                ):
                    self.continuous[j.position_start()] = True

    def GripperValueProblem(self, value: float, *, command: bool) -> str:
        """Why ``value`` is not a valid gripper position ("" if it is). A
        position must lie within the driving joints' limits; a command (a
        squeeze) may lie beyond them by at most one stroke, since the PD
        then presses the fingers with stiffness × overshoot."""
        for i in self.gripper_positions:
            lo = self.plant.GetPositionLowerLimits()[i]
            hi = self.plant.GetPositionUpperLimits()[i]
            margin = (hi - lo) if command and np.isfinite(hi - lo) else 0.0
            if not (
                np.isfinite(value)
                and lo - margin - 1e-9 <= value <= hi + margin + 1e-9
            ):
                name = self.plant.get_joint(self._joint_of_position[i]).name()
                what = "a command within one stroke of" if command else "within"
                return (
                    f"{value} is not {what} the limits [{lo}, {hi}] of "
                    f"{name!r} (the model's units)"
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
        """q (plant order) with the driving gripper joints at ``value`` and
        their mimic joints following."""
        q = np.array(q, dtype=float)
        q[self.gripper_positions] = value
        return self.FollowMimics(q)

    def FollowMimics(self, q: np.ndarray) -> np.ndarray:
        """q (plant order) with each mimic joint where its driver puts it."""
        q = np.array(q, dtype=float)
        for c in self.couplers:
            q[c.follower] = c.ratio * q[c.driver] + c.offset
        return q

    def Unwrap(self, q: np.ndarray, q_reference: np.ndarray) -> np.ndarray:
        """q with each continuous joint moved by a multiple of 2π to lie
        within π of q_reference (so that no motion swings a full turn)."""
        q = np.array(q, dtype=float)
        c = self.continuous
        q[c] -= 2 * np.pi * np.round((q[c] - q_reference[c]) / (2 * np.pi))
        return q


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


def ReadMimics(model_file: str) -> list[tuple[str, str, float, float]]:
    """(follower, driver, ratio, offset) joint names of the mimic joints of a
    model file: URDF ``<mimic joint= multiplier= offset=>`` and SDFormat
    ``<drake:mimic joint= multiplier= offset=>``. (Drake makes them coupler
    constraints on discrete SAP plants, and pydrake does not expose the
    constraints' specs, so the file is read here.)"""
    try:
        root = ElementTree.parse(model_file).getroot()
    except (ElementTree.ParseError, OSError):
        return []
    out = []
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

"""The corpus of robot-description pathologies (tests/robots/): each
fixture has one thing real descriptions do; its fix is the lines marked
"# fix". With the fix it loads, plans and (some) simulate; without it the
error names the field, or the verdict says what went wrong."""

import numpy as np
import pytest
from robot_corpus import CORPUS, Fixture, PublishedMeshes

from incapability.diagrams.reaction_run import JudgeRun, Outcome, RunReaction
from incapability.diagrams.scene import TaskStatics
from incapability.models.robot import LoadRobotConfig, RobotConfigError
from incapability.models.scenario import LoadScenario, ScenarioError
from incapability.systems.robot_model import MakeRobotOnlyModel

FIXTURES = sorted(p.stem for p in CORPUS.glob("*.yaml"))


def test_the_corpus_is_there():
    assert FIXTURES == [
        "meshed_pr2",
        "mimic_fingers",
        "no_collision_link",
        "opposite_signs",
        "overlapping_fingers",
        "pedestal_arm",
        "second_arm",
        "shadowing_package",
        "unlimited_base",
        "weak_shoulder",
        "wrapped_mimic_fingers",
    ]


@pytest.mark.parametrize("name", FIXTURES)
def test_fixed_descriptions_bind_and_hold_at_x_f(name):
    statics = TaskStatics(
        LoadScenario("lift", robot=str(CORPUS / f"{name}.yaml"))
    )
    assert statics.holds() and statics.max_force > 5.0


def test_floating_root_needs_a_mount(tmp_path):
    with pytest.raises(RobotConfigError) as e:
        MakeRobotOnlyModel(
            LoadRobotConfig(Fixture("pedestal_arm", tmp_path, fixed=False))
        )
    assert "'base.mount'" in str(e.value) and "base_link" in str(e.value)
    # Mounted, the root is welded where the mount says.
    config = LoadRobotConfig(Fixture("pedestal_arm", tmp_path))
    config.base.mount.xyz = [0.1, -0.2, 0.3]
    robot = MakeRobotOnlyModel(config)
    assert robot.plant.num_positions() == 10  # torso, 7 arm, 2 fingers
    context = robot.plant.CreateDefaultContext()
    np.testing.assert_allclose(
        robot.body_point_frames["base"].CalcPoseInWorld(context).translation(),
        [0.1, -0.2, 0.3],
        atol=1e-12,
    )


@pytest.mark.parametrize(
    "base, when",
    [
        # A mount fixes a base; this one moves.
        (
            "{type: joints, joints: [base_x, base_y, base_yaw], "
            "mount: {xyz: [0, 0, 0]}}",
            "load",
        ),
        # The model's joints already hold its root to the world.
        ("{type: none, mount: {xyz: [0, 0, 0]}}", "bind"),
    ],
)
def test_a_mount_where_none_can_be_is_refused(tmp_path, base, when):
    text = (CORPUS / "weak_shoulder.yaml").read_text()
    text = text.replace(
        "base: {type: joints, joints: [base_x, base_y, base_yaw]}",
        f"base: {base}",
    ).replace("../../models/", f"{CORPUS}/../../models/")
    path = tmp_path / "mounted.yaml"
    path.write_text(text)
    with pytest.raises(RobotConfigError, match="'base.mount'"):
        MakeRobotOnlyModel(LoadRobotConfig(str(path)))


def test_unlimited_base_actuators_get_base_effort(tmp_path):
    for fixed, expected in (
        (True, [1500, 1500, 600]),
        (False, [2000, 2000, 1000]),
    ):
        config = LoadRobotConfig(
            Fixture("unlimited_base", tmp_path, fixed=fixed)
        )
        robot = MakeRobotOnlyModel(config)
        effort = robot.EffortLimits()[robot.base_velocities]
        np.testing.assert_array_equal(effort, expected)


@pytest.mark.parametrize(
    "name, pair",
    [
        ("no_collision_link", ("r_forearm_roll_link", "r_upper_arm_roll_link")),
        ("second_arm", ("base_link", "l_arm_tucked")),
    ],
)
def test_a_start_pose_in_collision_names_the_pair(tmp_path, name, pair):
    with pytest.raises(ScenarioError) as e:
        TaskStatics(
            LoadScenario("lift", robot=Fixture(name, tmp_path, fixed=False))
        )
    message = str(e.value)
    assert (
        "'start_positions'" in message and "collision_filter_groups" in message
    )
    assert f"{name}::{pair[0]} ↔ {name}::{pair[1]}" in message
    assert "mm" in message


def test_a_package_that_shadows_pydrakes_replaces_it():
    # pydrake knows drake_models as a remote package; without the
    # replacement the parser would try to download it (no network here).
    robot = MakeRobotOnlyModel(
        LoadRobotConfig(str(CORPUS / "shadowing_package.yaml"))
    )
    assert robot.plant.num_positions() == 10


def test_without_a_counterbalance_the_arm_cannot_hold_itself(tmp_path):
    statics = TaskStatics(
        LoadScenario(
            "lift", robot=Fixture("weak_shoulder", tmp_path, fixed=False)
        )
    )
    assert not statics.holds() and statics.max_force == 0.0
    (weak,) = statics.failing()
    assert weak.joint == "r_shoulder_lift" and weak.effort_limit == 8.0
    assert "cannot hold itself" in statics.Describe()
    assert "r_shoulder_lift needs 12." in statics.Describe()


@pytest.mark.parametrize(
    "name",
    [
        "pedestal_arm",
        "weak_shoulder",
        "overlapping_fingers",
        "opposite_signs",
        "mimic_fingers",
    ],
)
def test_fixed_descriptions_plan_lift(name):
    from incapability.diagrams.planning import MakeAttemptProblem
    from incapability.systems.attempt_optimization import (
        AttemptOptions,
        PlanAttempt,
    )

    scenario = LoadScenario("lift", robot=str(CORPUS / f"{name}.yaml"))
    result = PlanAttempt(MakeAttemptProblem(scenario), AttemptOptions())
    assert result.success
    # The elbow rises (the lift attempt of paper Fig. 5).
    assert result.displacements["elbow"][2] > 0.05


def test_a_fixed_base_refuses_a_task_that_frees_the_base():
    with pytest.raises(ScenarioError, match="'base_free'.*fixed base"):
        TaskStatics(
            LoadScenario("push", robot=str(CORPUS / "pedestal_arm.yaml"))
        )


def _PadGap(
    robot, value: float, depth: float, inner: float, link: str = "finger"
) -> float:
    """The distance between the two pads' inner faces ``depth`` along each
    finger's ``link`` (r_gripper_{l,r}_<link>_link; in its frame, the face
    ``inner`` off its origin toward the midplane), by the plant's
    kinematics at gripper value ``value``."""
    plant = robot.plant
    context = plant.CreateDefaultContext()
    q = robot.SetGripper(plant.GetPositions(context), value)
    plant.SetPositions(context, q)
    points = []
    for side, sign in (("l", -1.0), ("r", 1.0)):
        body = plant.GetBodyByName(f"r_gripper_{side}_{link}_link")
        points.append(
            body.EvalPoseInWorld(context) @ np.array([depth, sign * inner, 0])
        )
    return float(np.linalg.norm(points[0] - points[1]))


def test_opposite_signs_drive_both_fingers(tmp_path):
    with pytest.raises(RobotConfigError) as e:
        MakeRobotOnlyModel(
            LoadRobotConfig(Fixture("opposite_signs", tmp_path, fixed=False))
        )
    assert "'gripper.open'" in str(e.value)
    assert "'r_gripper_r_finger' at 0.045" in str(e.value)
    robot = MakeRobotOnlyModel(
        LoadRobotConfig(str(CORPUS / "opposite_signs.yaml"))
    )
    q = robot.SetGripper(np.zeros(robot.plant.num_positions()), 0.045)
    np.testing.assert_allclose(q[robot.gripper_positions], [0.045, -0.045])
    # Both fingers open: the pads' inner faces (in each finger's y = 0
    # plane) are as far apart as gripper.widths says, closed and open.
    for value, width in robot.config.gripper.widths:
        assert _PadGap(robot, value, 0.155, 0.0) == pytest.approx(width)


def test_overlapping_fingers_are_named_until_the_gripper_filters_them(
    tmp_path,
):
    with pytest.raises(ScenarioError) as e:
        TaskStatics(
            LoadScenario(
                "lift",
                robot=Fixture("overlapping_fingers", tmp_path, fixed=False),
            )
        )
    message = str(e.value)
    assert (
        "overlapping_fingers::r_gripper_l_finger_link ↔ "
        "overlapping_fingers::r_gripper_r_finger_link (overlap by 20.0 mm)"
    ) in message
    assert "gripper.filter_self: true" in message


def test_mimic_fingers_follow_and_the_width_table_matches_the_model(
    tmp_path,
):
    robot = MakeRobotOnlyModel(
        LoadRobotConfig(str(CORPUS / "mimic_fingers.yaml"))
    )
    followers = {
        robot.plant.GetJointByName(name).position_start()
        for name in (
            "r_gripper_r_finger",
            "r_gripper_l_finger_tip",
            "r_gripper_r_finger_tip",
        )
    }
    assert {c.follower for c in robot.couplers} == followers
    assert robot.plant.num_actuators() == 9  # none on the followers
    # The table's widths are the opening between the pads' inner faces (2
    # cm off the fingertips' pivots), the followers where the couplers put
    # them; the tips keep the pads parallel, so the opening is the same at
    # both ends of the pads (2 cm behind the tip pivots and 4 cm ahead).
    for value, width in robot.config.gripper.widths:
        for depth in (-0.02, 0.04):
            assert _PadGap(
                robot, value, depth, 0.02, link="finger_tip"
            ) == pytest.approx(width, abs=1e-4)
    # The lift's 7 cm cup becomes finger angles: open fully on arrival,
    # the squeeze inside the cup's asin(0.5) = 0.524 rad by 200 N's worth.
    scenario = LoadScenario("lift", robot=str(CORPUS / "mimic_fingers.yaml"))
    assert scenario.gripper_open == pytest.approx(0.7)
    assert 0.45 < scenario.gripper_command < 0.524
    with pytest.raises(ScenarioError, match="'gripper.widths'"):
        LoadScenario(
            "lift", robot=Fixture("mimic_fingers", tmp_path, fixed=False)
        )


def _LagTime(run) -> float:
    """When the hand first lagged its command toward x_d by the
    detector's min_lead."""
    lead = run.diagnostics[:, run.diagnostic_names.index("lead")]
    return float(run.times[np.argmax(lead >= 0.01)])


@pytest.mark.slow
def test_a_counterbalanced_weak_arm_plays_the_whole_reaction():
    run = RunReaction(
        LoadScenario("lift", robot=str(CORPUS / "weak_shoulder.yaml"))
    )
    verdict = JudgeRun(run)
    assert verdict.outcome is Outcome.AS_DESIGNED, verdict.Describe()
    assert run.detection_time is not None
    assert 0.0 <= run.detection_time - _LagTime(run) <= 0.5
    names = [p.name for p in run.phases]
    for k in (1, 2, 3):
        assert f"attempt_{k}" in names and f"rewind_{k}" in names
    assert run.max_ee_drift_attempt() <= 0.005


@pytest.mark.slow
def test_without_the_counterbalance_the_hand_never_reaches_x_f(tmp_path):
    run = RunReaction(
        LoadScenario(
            "lift", robot=Fixture("weak_shoulder", tmp_path, fixed=False)
        )
    )
    verdict = JudgeRun(run)
    assert verdict.outcome is Outcome.NEVER_REACHED_X_F
    assert verdict.exit_code == 3
    assert verdict.closest_to_x_f > 0.02
    assert "never reached x_f" in verdict.Describe()


@pytest.mark.slow
def test_a_fixed_arm_on_a_mount_simulates_lift():
    run = RunReaction(
        LoadScenario("lift", robot=str(CORPUS / "pedestal_arm.yaml"))
    )
    verdict = JudgeRun(run)
    assert verdict.outcome is Outcome.AS_DESIGNED, verdict.Describe()
    assert run.max_ee_drift_attempt() <= 0.005


@pytest.mark.slow
def test_revolute_mimic_fingers_hold_the_cup_through_the_reaction():
    """The cup stays in the grasp of one driven finger and its mimics. With
    flat pads on the fingers themselves (no fingertips) the pads met the
    cup in a V that pushed it out: drift 5.3 mm, slip 4.3 mm, almost all
    along the hand's x axis."""
    run = RunReaction(
        LoadScenario("lift", robot=str(CORPUS / "mimic_fingers.yaml"))
    )
    verdict = JudgeRun(run)
    assert verdict.outcome is Outcome.AS_DESIGNED, verdict.Describe()
    assert run.max_ee_drift_attempt() <= 0.005
    assert run.max_slip_attempt() <= 0.005


def test_reachable_only_in_collision_names_the_pairs():
    from incapability.diagrams.scene import (
        MakePlanningScene,
        SolveTaskConfigurations,
    )

    # The lift's x_f 6 cm lower: the hand reaches it only inside the table.
    scenario = LoadScenario("lift")
    scenario.x_f = [0.65, -0.20, 0.70]
    with pytest.raises(ScenarioError) as e:
        SolveTaskConfigurations(MakePlanningScene(scenario), scenario)
    message = str(e.value)
    assert (
        "reachable only in collision (nearest such configuration: " in message
    )
    assert "pr2_like::" in message and " ↔ " in message and "mm)" in message


def _OrangePixels(robot) -> int:
    """Pixels of the video renderer's wide lift view in the colour the
    published fixture's COLLADA visuals give (ColladaBox's MESH_RGBA, lit)."""
    from incapability.diagrams.outputs.camera import CameraPose
    from incapability.diagrams.outputs.video import LookAt, SceneRenderer

    scenario = LoadScenario("lift", robot=str(robot))
    renderer = SceneRenderer(scenario=scenario)
    image = renderer.Render(
        q=renderer.default_robot_positions,
        object_pose=None,
        size=(320, 240),
        X_WC=LookAt(*CameraPose(scenario, wide=True)),
    ).astype(int)
    r, g, b = image[..., 0], image[..., 1], image[..., 2]
    return int(np.sum((r > 120) & (r - b > 60) & (r - g > 25)))


def test_a_published_urdf_with_stl_and_collada_meshes(tmp_path, capsys):
    """Published URDFs (the ROS descriptions of UR, Franka, PR2) carry STL
    collision meshes, which Drake does not load, and COLLADA visuals,
    which its video renderer skips. Unfixed, check exits 2 naming the
    field, the mesh and the fix; the fix is `robots convert`, whose copy
    checks clean, plans lift as the boxes it was made of do (the same
    knots), and is drawn in videos."""
    from incapability.diagrams.cli.main import main
    from incapability.diagrams.planning import MakeAttemptProblem
    from incapability.systems.attempt_optimization import (
        AttemptOptions,
        PlanAttempt,
    )

    robot = PublishedMeshes(tmp_path / "published")
    assert main(["robots", "check", str(robot), "--task", "lift"]) == 2
    err = capsys.readouterr().err
    assert "field 'model'" in err and "collision mesh meshes/" in err
    assert f"incapability robots convert {robot} --out DIR" in err
    out = tmp_path / "out"
    assert main(["robots", "convert", str(robot), "--out", str(out)]) == 0
    converted = out / "published.yaml"
    assert f"wrote {converted}" in capsys.readouterr().out
    assert main(["robots", "check", str(converted), "--task", "lift"]) == 0
    assert "meshes: 5 collision .obj, 6 visual .obj" in capsys.readouterr().out
    plans = [
        PlanAttempt(
            MakeAttemptProblem(LoadScenario("lift", robot=str(r))),
            AttemptOptions(),
        )
        for r in (CORPUS / "mimic_fingers.yaml", converted)
    ]
    assert all(p.success for p in plans)
    np.testing.assert_array_equal(plans[0].knots, plans[1].knots)
    # COLLADA visuals alone load, but check says videos miss them (exit
    # 1); the converted copy's are drawn (2050 against 855 here, the
    # table's brown the rest).
    visuals = PublishedMeshes(tmp_path / "visuals", collisions=False)
    assert main(["robots", "check", str(visuals), "--task", "lift"]) == 1
    assert "missing from videos (Meshcat draws it)" in capsys.readouterr().out
    assert _OrangePixels(converted) > _OrangePixels(visuals) + 500

"""A Meshcat view of a task: the robot at q_s, then at the failure point,
with the end-effector and body-point frames drawn so that a user can check
a robot description, and the failure point x_f and the goal x_d marked."""

import numpy as np
from pydrake.geometry import (
    Meshcat,
    MeshcatVisualizer,
    MeshcatVisualizerParams,
    Role,
)
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.systems.framework import DiagramBuilder
from pydrake.visualization import AddFrameTriadIllustration

from incapability.diagrams.outputs.camera import CameraPose
from incapability.diagrams.outputs.recording import DrawGoal
from incapability.diagrams.scene import (
    AddRobotAndScene,
    FinalizeTaskPlant,
    MakePlanningScene,
    SolveTaskConfigurations,
)
from incapability.models.scenario import Scenario

# Seconds the recording spends on each of q_s -> q_f.
_MOVE_TIME = 1.5


def RecordTaskPoses(scenario: Scenario, meshcat: Meshcat) -> None:
    """Publishes to ``meshcat`` a recording that moves the robot from q_s to
    the failure configuration q_f (tool frame at x_f) and back, with a
    triad at the end-effector and at each body point (x red, y green, z
    blue) and markers at x_f and x_d."""
    configurations = SolveTaskConfigurations(
        MakePlanningScene(scenario), scenario
    )
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, time_step=0.0)
    handles = AddRobotAndScene(plant, scenario)
    FinalizeTaskPlant(plant, scene_graph, handles)
    for name, frame in handles.robot_model.frames().items():
        AddFrameTriadIllustration(
            scene_graph=scene_graph,
            frame=frame,
            length=0.12 if name == "ee" else 0.2,
            radius=0.004,
            name=f"frame_{name}",
        )
    visualizer = MeshcatVisualizer.AddToBuilder(
        builder,
        scene_graph,
        meshcat,
        MeshcatVisualizerParams(role=Role.kIllustration),
    )
    diagram = builder.Build()
    context = diagram.CreateDefaultContext()
    plant_context = plant.GetMyMutableContextFromRoot(context)
    q_s, q_f = configurations.q_s, configurations.q_f
    DrawGoal(meshcat, "/aids/goal", scenario.x_f, scenario.x_d)
    meshcat.SetCameraPose(*CameraPose(scenario))
    visualizer.StartRecording(set_transforms_while_recording=False)
    for t in np.linspace(0.0, 2 * _MOVE_TIME, 61):
        s = 1.0 - abs(t - _MOVE_TIME) / _MOVE_TIME
        context.SetTime(t)
        plant.SetPositions(
            plant_context, handles.robot, (1 - s) * q_s + s * q_f
        )
        visualizer.ForcedPublish(visualizer.GetMyContextFromRoot(context))
    visualizer.StopRecording()
    visualizer.PublishRecording()

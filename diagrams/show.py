"""A Meshcat view of a task: the robot at q_s, then at the failure point."""

import numpy as np
from pydrake.geometry import (
    Meshcat,
    MeshcatVisualizer,
    MeshcatVisualizerParams,
    Role,
)
from pydrake.multibody.plant import AddMultibodyPlantSceneGraph
from pydrake.systems.framework import DiagramBuilder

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
    the failure configuration q_f (tool frame at x_f) and back."""
    configurations = SolveTaskConfigurations(
        MakePlanningScene(scenario), scenario
    )
    builder = DiagramBuilder()
    plant, scene_graph = AddMultibodyPlantSceneGraph(builder, time_step=0.0)
    handles = AddRobotAndScene(plant, scenario)
    FinalizeTaskPlant(plant, scene_graph, handles)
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

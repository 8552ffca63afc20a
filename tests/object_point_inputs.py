"""The detector's object-point inputs for a plant state, through a real
ObjectPoint on the plant's own body-pose and body-velocity ports."""

from incapability.systems.object_point import ObjectPoint


def ObjectPointAt(plant, body, p_WO0, x):
    """(p_WO, v_WO) of the point of ``body`` that is at ``p_WO0`` at the
    plant's default positions, with the plant at state ``x``."""
    dut = ObjectPoint(plant=plant, body=body, p_WO0=p_WO0)
    plant_context = plant.CreateDefaultContext()
    plant.SetPositionsAndVelocities(plant_context, x)
    context = dut.CreateDefaultContext()
    dut.get_body_poses_input_port().FixValue(
        context, plant.get_body_poses_output_port().Eval(plant_context)
    )
    dut.get_body_spatial_velocities_input_port().FixValue(
        context,
        plant.get_body_spatial_velocities_output_port().Eval(plant_context),
    )
    return (
        dut.get_point_output_port().Eval(context),
        dut.get_velocity_output_port().Eval(context),
    )


def FixObjectPoint(detector, context, plant, body, p_WO0, x):
    """Fixes the detector's object_point and object_velocity inputs."""
    p_WO, v_WO = ObjectPointAt(plant, body, p_WO0, x)
    detector.get_object_point_input_port().FixValue(context, p_WO)
    detector.get_object_velocity_input_port().FixValue(context, v_WO)

"""Would the robot's joint PD be stable as an explicit controller?

The controller's PD (diagrams/controller.py) is SAP's implicit one on the
plant's actuators. This prints why: per robot, sweeping its elbow from one
limit to the other (the other joints at the description's start pose), the
spectral radius of the explicit discrete loop that the controller used
before, v⁺ = v + h M(q)⁻¹ (−K q − D v), q⁺ = q + h v⁺, with its K and its
D = 2 √(K M_ii) set at the start pose, over the arm's joints, at the
plant's 1 ms step. Above 1 the explicit PD diverges; SAP's implicit PD is
stable at any inertia.

    python benchmarks/pd_stability.py --robots pr2_like mobile_ur
"""

import argparse

import numpy as np

from incapability.diagrams.controller import JointDamping, JointStiffness
from incapability.models.robot import LoadRobotConfig
from incapability.systems.robot_model import MakeRobotOnlyModel


def SpectralRadius(robot_model, q, K, D, h):
    """Of the explicit loop over the arm's velocities at q."""
    plant = robot_model.plant
    context = plant.CreateDefaultContext()
    plant.SetPositions(context, q)
    arm = [
        plant.GetJointByName(name, robot_model.instance).velocity_start()
        for name in robot_model.config.arm_joints
    ]
    M = plant.CalcMassMatrix(context)[np.ix_(arm, arm)]
    M_inv = np.linalg.inv(M)
    n = len(arm)
    Av = np.hstack(
        [-h * M_inv @ np.diag(K[arm]), np.eye(n) - h * M_inv @ np.diag(D[arm])]
    )
    Aq = np.hstack([np.eye(n), np.zeros((n, n))]) + h * Av
    return float(np.abs(np.linalg.eigvals(np.vstack([Aq, Av]))).max())


def main():
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument(
        "--robots", nargs="+", default=["pr2_like", "mobile_ur"]
    )
    parser.add_argument("--steps", type=int, default=9)
    parser.add_argument("--time-step", type=float, default=1e-3)
    args = parser.parse_args()
    print("| robot | elbow joint | elbow position | spectral radius |")
    print("|---|---|---|---|")
    for name in args.robots:
        config = LoadRobotConfig(name)
        robot_model = MakeRobotOnlyModel(config)
        plant = robot_model.plant
        q_start = plant.GetDefaultPositions()
        for joint_name, value in config.start_positions.items():
            joint = plant.GetJointByName(joint_name, robot_model.instance)
            q_start[joint.position_start()] = value
        K = JointStiffness(robot_model)
        D = JointDamping(robot_model, q_start, K)
        (elbow,) = [j for j in config.arm_joints if "elbow" in j]
        joint = plant.GetJointByName(elbow, robot_model.instance)
        lo = max(joint.position_lower_limits()[0], -np.pi)
        hi = min(joint.position_upper_limits()[0], np.pi)
        for value in np.linspace(lo, hi, args.steps):
            q = q_start.copy()
            q[joint.position_start()] = value
            rho = SpectralRadius(robot_model, q, K, D, args.time_step)
            print(f"| {name} | {elbow} | {value:+.3f} | {rho:.3f} |")


if __name__ == "__main__":
    main()

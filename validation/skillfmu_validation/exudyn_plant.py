"""A second, independent plant: the arm as an exudyn KinematicTree built with `exudyn.robotics` from the
same robot description, driven in lock-step by a joint-torque FMU.

Model (exudyn's own conversions, none of ours):
  * `Robot` with one `RobotLink` per joint: jointType 'Rz', localHT = StdDH2HT([0, d, a, alpha]) so the
    link frame is DH frame i (standard DH, T_i = Rz(q_i) Tz(d_i) Tx(a_i) Rx(alpha_i)); COM and
    inertia about the COM are given in link (frame-i) coordinates exactly as in robots/*.json, and
    Robot.CreateKinematicTree moves them into the joint frame with exudyn's RigidBodyInertia.Transformed.
  * base: exudyn's KinematicTree takes only a base translation (CreateKinematicTree uses
    base.HT.translation), so a rotated base is refused here rather than silently dropped.
  * armature (reflected rotor inertia): KinematicTree has no armature field; an ObjectGenericODE2 on
    the tree's own coordinate node adds massMatrix = diag(armature), exactly MuJoCo's joint armature
    (a diagonal term in M, no gyroscopic coupling).
  * joint torques: KinematicTree.jointForceVector, set before every step from the FMU's output at
    the step's start state (zero-order hold over the step, as in the MuJoCo master loop).
  * integrator: exudyn's implicit generalized-alpha (spectral radius 0.9, full Newton per step to
    1e-12), fixed step h, initial acceleration 0 (run() says why); gravity -9.81 z.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
from fmpy.fmi2 import fmi2True

from .fmu_io import OpenFmu, indexed


@dataclass
class ExudynResult:
    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    q_ref: np.ndarray
    qd_ref: np.ndarray
    tau: np.ndarray
    wall_s: float

    @property
    def steps_per_s(self) -> float:
        return (len(self.t) - 1) / self.wall_s


def build(robot, q0):
    """(SystemContainer, mbs, node, kinematic-tree object) for the arm at rest at q0."""
    import exudyn as exu
    from exudyn.itemInterface import ObjectGenericODE2
    from exudyn.robotics import Robot, RobotBase, RobotLink, RobotTool, StdDH2HT

    base = robot.raw["base"]
    if any(abs(float(x)) > 0.0 for x in base["rpy"]):
        raise NotImplementedError(
            f"{robot.name}: exudyn KinematicTree supports a translated base only, not rpy = {base['rpy']}"
        )
    if any(j.theta_offset != 0.0 for j in robot.joints):
        raise NotImplementedError(f"{robot.name}: theta_offset != 0 is not handled")
    base_ht = np.eye(4)
    base_ht[:3, 3] = base["xyz"]
    ex_robot = Robot(
        gravity=[0.0, 0.0, -9.81],
        base=RobotBase(HT=base_ht),
        tool=RobotTool(HT=np.eye(4)),
        referenceConfiguration=[0.0] * robot.n,
    )
    for j in robot.joints:
        ex_robot.AddLink(
            RobotLink(
                mass=j.link.mass,
                COM=j.link.com,
                inertia=j.link.inertia,
                localHT=StdDH2HT([0.0, j.d, j.a, j.alpha]),
                jointType="Rz",
            )
        )
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    tree = ex_robot.CreateKinematicTree(mbs)
    node, obj = tree["nodeGeneric"], tree["objectKinematicTree"]
    mbs.SetNodeParameter(node, "initialCoordinates", list(map(float, q0)))
    mbs.SetObjectParameter(obj, "jointForceVector", [0.0] * robot.n)
    arm = robot.array("armature")
    if arm.any():
        mbs.AddObject(
            ObjectGenericODE2(
                nodeNumbers=[node],
                massMatrix=np.diag(arm),
                stiffnessMatrix=np.zeros((robot.n, robot.n)),
                dampingMatrix=np.zeros((robot.n, robot.n)),
                forceVector=[0.0] * robot.n,
            )
        )
    mbs.Assemble()
    return SC, mbs, node, obj


def run(
    robot, fmu: OpenFmu, q0, q_ref: np.ndarray, qd_ref: np.ndarray, h: float = 1e-3, substeps: int = 1
) -> ExudynResult:
    """Lock-step with an initialized FMU whose tau_ff input stays 0. q_ref, qd_ref: (N+1, n) at t_k = k h.
    substeps > 1: exudyn integrates with h / substeps, the FMU torque held over each h."""
    import exudyn as exu

    n, steps = robot.n, q_ref.shape[0] - 1
    SC, mbs, node, obj = build(robot, q0)
    inputs = fmu.port(
        indexed("q", n) + indexed("qd", n) + indexed("q_ref", n) + indexed("qd_ref", n) + indexed("tau_ff", n)
    )
    inputs.values[:] = 0.0
    outputs = fmu.port(indexed("tau", n))
    u = inputs.values
    t_log = np.arange(steps + 1) * h
    q_log, qd_log, tau_log = np.empty((steps + 1, n)), np.empty((steps + 1, n)), np.empty((steps + 1, n))
    state = {"k": 0, "sub": 0}
    coord, coord_t = exu.OutputVariableType.Coordinates, exu.OutputVariableType.Coordinates_t

    def pre_step(mbs_, t):
        # Called once per step at its start state; k from the step counter, not from t, so round-off
        # in exudyn's time cannot skip or repeat a reference sample.
        state["sub"] += 1
        if (state["sub"] - 1) % substeps:
            return True  # inside a controller step: the torque is held
        k = state["k"]
        if k > steps - 1:
            return True
        q = mbs_.GetNodeOutput(node, coord)
        qd = mbs_.GetNodeOutput(node, coord_t)
        u[:n], u[n : 2 * n], u[2 * n : 3 * n], u[3 * n : 4 * n] = q, qd, q_ref[k], qd_ref[k]
        inputs.set(fmu.fmu)
        fmu.fmu.fmi2DoStep(fmu.fmu.component, t_log[k], h, fmi2True)
        tau = outputs.get(fmu.fmu).copy()
        mbs_.SetObjectParameter(obj, "jointForceVector", tau.tolist())
        q_log[k], qd_log[k], tau_log[k] = q, qd, tau
        state["k"] = k + 1
        return True

    mbs.SetPreStepUserFunction(pre_step)
    sim = exu.SimulationSettings()
    sim.timeIntegration.numberOfSteps = steps * substeps
    sim.timeIntegration.endTime = steps * h
    sim.timeIntegration.verboseMode = 0
    sim.timeIntegration.newton.useModifiedNewton = False
    sim.timeIntegration.newton.relativeTolerance = 1e-12
    sim.timeIntegration.newton.absoluteTolerance = 1e-12
    sim.timeIntegration.adaptiveStep = False  # a fixed 1 ms step, like the MuJoCo plant
    # Generalized-alpha carries the acceleration as a state. By default it is initialised from the
    # forces at t = 0, evaluated before the first pre-step sets the FMU torque, i.e. free fall
    # under gravity; that spurious start kicks the arm by ~1e-4 rad. Every run here starts at rest
    # at a reference where the FMU's G0 equals the plant's gravity (to ~1e-15, the cross-check),
    # so the true initial acceleration is zero.
    sim.timeIntegration.generalizedAlpha.computeInitialAccelerations = False
    sim.solution.file.write = False  # exudyn 1.13 names (the older solutionSettings.* are deprecated)
    sim.solution.sensors.writePeriod = 1e9
    sim.show.statistics = False
    sim.show.computationTime = False
    wall0 = time.perf_counter()
    mbs.SolveDynamic(sim)
    wall = time.perf_counter() - wall0
    if state["k"] != steps:
        raise RuntimeError(f"exudyn took {state['k']} controller steps, expected {steps}")
    q_log[steps] = mbs.GetNodeOutput(node, coord)
    qd_log[steps] = mbs.GetNodeOutput(node, coord_t)
    tau_log[steps] = tau_log[steps - 1]
    return ExudynResult(t_log, q_log, qd_log, q_ref.copy(), qd_ref.copy(), tau_log, wall)

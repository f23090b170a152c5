"""The UR5e arm built into an MjSpec from its published DH parameters.

Universal Robots publish the UR5e's kinematics in standard Denavit–Hartenberg
form: joint ``k`` turns about z of frame ``k−1`` and the next frame follows by
``Tz(d_k)·Tx(a_k)·Rx(α_k)``. Built as a MuJoCo body chain, link ``k`` carries
hinge ``k`` about its local z at its origin and holds link ``k+1`` at exactly
that fixed offset, so MuJoCo's forward kinematics is the DH chain. Masses, joint
ranges, speed and torque limits are the data-sheet values; each joint has a
stiff position servo and the links are gravity compensated, as UR's
controller does.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from tactree.sim.spatial import quat_from_matrix, rot_x

__all__ = ["UR5E", "ArmKinematics", "add_ur5e", "ARM_COLLISION", "ENV_COLLISION", "HOLDER_COLLISION", "WIRE_COLLISION"]

ENV_COLLISION = 1
"""contype bit of the board, fixtures, connectors and tools."""
ARM_COLLISION = 2
"""contype bit of arm links: they touch the environment and wires, never each other."""
WIRE_COLLISION = 4
"""contype bit of wire segments (wire–wire contacts are a fidelity setting)."""
HOLDER_COLLISION = 8
"""contype bit of connector holders: they touch connectors and the gripper, while wires pass them as through
the slot a real holder leaves for them."""


@dataclass(frozen=True)
class ArmKinematics:
    """Published kinematic and dynamic data of a 6-DoF UR arm."""

    d: tuple[float, ...]
    a: tuple[float, ...]
    alpha: tuple[float, ...]
    masses: tuple[float, ...]
    q_min: tuple[float, ...]
    q_max: tuple[float, ...]
    qd_max: tuple[float, ...]
    """Joint speed limits [rad/s]."""
    torque_max: tuple[float, ...]
    link_radius: tuple[float, ...]


_TWO_PI = 2 * np.pi
UR5E = ArmKinematics(
    d=(0.1625, 0.0, 0.0, 0.1333, 0.0997, 0.0996),
    a=(0.0, -0.425, -0.3922, 0.0, 0.0, 0.0),
    alpha=(np.pi / 2, 0.0, 0.0, np.pi / 2, -np.pi / 2, 0.0),
    masses=(3.761, 8.058, 2.846, 1.37, 1.3, 0.365),
    q_min=(-_TWO_PI, -_TWO_PI, -np.pi, -_TWO_PI, -_TWO_PI, -_TWO_PI),
    q_max=(_TWO_PI, _TWO_PI, np.pi, _TWO_PI, _TWO_PI, _TWO_PI),
    qd_max=(np.pi,) * 6,
    torque_max=(150.0, 150.0, 150.0, 28.0, 28.0, 28.0),
    link_radius=(0.06, 0.054, 0.045, 0.038, 0.038, 0.032),
)
"""UR5e: DH from Universal Robots' data; 180 °/s on every joint; elbow limited to ±180°."""

SERVO_KP = 4000.0
"""Position-servo stiffness [N·m/rad]: 1 mrad of error costs 4 N·m, so motions track within ≈ 0.1 mm."""
SERVO_KV = 120.0
"""Servo damping [N·m·s/rad]."""
ARMATURE = 0.1
"""Reflected rotor inertia [kg·m²] (harmonic drives); keeps the stiff servos stable at 2–4 ms steps."""


def add_ur5e(spec: mujoco.MjSpec, parent: mujoco.MjsBody, prefix: str, pos: np.ndarray, quat: np.ndarray,
             kin: ArmKinematics = UR5E) -> mujoco.MjsBody:
    """Add arm ``prefix`` (joints ``{prefix}/j1…j6``, actuators of the same names) and return its flange body.

    The flange body's frame is the DH tool frame: z out of the tool flange.
    """
    base = parent.add_body(name=f"{prefix}/base", pos=pos, quat=quat)
    base.add_geom(name=f"{prefix}/base_geom", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[0.075, 0.04, 0], pos=[0, 0, 0.04],
                  contype=0, conaffinity=0, rgba=[0.3, 0.3, 0.35, 1])
    body = base
    offset_pos, offset_quat = np.zeros(3), np.array([1.0, 0, 0, 0])
    for k in range(6):
        body = body.add_body(name=f"{prefix}/link{k + 1}", pos=offset_pos, quat=offset_quat, gravcomp=1.0)
        joint = body.add_joint(name=f"{prefix}/j{k + 1}", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, 0, 1],
                               range=[kin.q_min[k], kin.q_max[k]], armature=ARMATURE, damping=1.0)
        joint.limited = mujoco.mjtLimited.mjLIMITED_TRUE
        # The link's body spans from its origin to the next origin, Tz(d)·Tx(a) in this frame.
        end = np.array([kin.a[k], 0.0, kin.d[k]])
        start = np.zeros(3)
        length = float(np.linalg.norm(end))
        shape = {"type": mujoco.mjtGeom.mjGEOM_CAPSULE, "fromto": np.concatenate([start, end])} if length > 1e-6 else {
            "type": mujoco.mjtGeom.mjGEOM_SPHERE}
        body.add_geom(name=f"{prefix}/link{k + 1}_geom", size=[kin.link_radius[k], 0, 0], contype=ARM_COLLISION,
                      conaffinity=ENV_COLLISION | WIRE_COLLISION, mass=kin.masses[k], rgba=[0.55, 0.6, 0.65, 1], **shape)
        offset_pos = end
        offset_quat = quat_from_matrix(rot_x(kin.alpha[k]))
        act = spec.add_actuator(name=f"{prefix}/j{k + 1}", target=f"{prefix}/j{k + 1}", trntype=mujoco.mjtTrn.mjTRN_JOINT)
        act.set_to_position(kp=SERVO_KP, kv=SERVO_KV)
        act.forcerange = [-kin.torque_max[k], kin.torque_max[k]]
        act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
        act.ctrlrange = [kin.q_min[k], kin.q_max[k]]
        act.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
    return body.add_body(name=f"{prefix}/flange", pos=offset_pos, quat=offset_quat)

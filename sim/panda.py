"""The programming-by-demonstration cell of thesis §6.3.5 in MuJoCo: a Panda-like 7-DoF arm with the Robotiq-like
tactile gripper of :mod:`tactree.sim.hands` as its end effector, a table, and a wooden block to pick and place.

* **Arm.** The kinematics are Franka Emika's published modified Denavit–Hartenberg parameters of the Panda (a, d, α
  per joint, and its joint limits); the links are capsules, no meshes. Each joint is a stiff position servo with
  gravity compensation (the Panda's own torque control holds its weight), and Cartesian velocity commands become
  joint set-points through damped least squares on the tool-centre point's Jacobian, the gripper held pointing down.
* **Gripper.** The parallel gripper with its 5 × 5 taxel pads, mounted on the flange, closing along world y in the
  ready pose.
* **Blocks.** Two wooden blocks of the thesis's Fig. 6.9 (a big one for the demonstrations, a thinner one for the
  generalisation test); the thesis gives no sizes, so: 50 mm and 30 mm thick across the jaws, 50 × 50 mm otherwise,
  beech at 700 kg/m³ (87 g and 52 g). A block is a free body on the table; it rests, slides and falls by contact.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import mujoco
import numpy as np

from tactree.sim.hands import GRIPPER_PAD_HEIGHT, HandRig, add_gripper, hand_spec, step_physics

__all__ = ["PandaRig", "build_panda", "PANDA_DH", "PANDA_LIMITS", "READY", "BLOCKS", "TABLE_TOP", "BLOCK_AT", "PLACE_AT"]

PANDA_DH: tuple[tuple[float, float, float], ...] = (
    (0.0, 0.333, 0.0), (0.0, 0.0, -np.pi / 2), (0.0, 0.316, np.pi / 2), (0.0825, 0.0, np.pi / 2),
    (-0.0825, 0.384, -np.pi / 2), (0.0, 0.0, np.pi / 2), (0.088, 0.0, np.pi / 2))
"""(a_{i−1}, d_i, α_{i−1}) of joints 1–7 [m, rad], Craig's convention (Franka Emika's robot documentation)."""
FLANGE_D = 0.107
"""Distance from joint 7's frame to the flange along its z [m]."""
PANDA_LIMITS = np.array([(-2.8973, 2.8973), (-1.7628, 1.7628), (-2.8973, 2.8973), (-3.0718, -0.0698),
                         (-2.8973, 2.8973), (-0.0175, 3.7525), (-2.8973, 2.8973)])
"""Joint position limits [rad] (Franka Emika)."""
READY = np.array([0.0, -0.3, 0.0, -2.2, 0.0, 1.9, np.pi / 4])
"""The arm's pose at the start of a demonstration [rad]."""
TABLE_TOP = 0.0
"""Height of the table's surface; the arm's base stands on it [m]."""
BLOCKS: dict[str, tuple[float, float, float]] = {"block": (0.025, 0.025, 0.025), "thin_block": (0.015, 0.025, 0.025)}
"""Half sizes of the blocks [m]: across the jaws (world y), along world x, height."""
_WOOD_DENSITY = 700.0
BLOCK_AT = np.array([0.45, -0.15])
"""Where the block stands on the table at the start (x, y) [m]."""
PLACE_AT = np.array([0.45, 0.15])
"""Where the demonstrations put it down (x, y) [m]."""
_LINK_RADIUS = 0.045
_ARM_KP, _ARM_KV = 3000.0, 150.0
"""Joint servo stiffness [N·m/rad] and damping [N·m·s/rad]."""
_DAMPING = 0.02
"""λ of the damped least squares [m]."""
_ROTATION_GAIN = 5.0
"""Rate at which an orientation error is taken out [1/s]."""


@dataclass
class PandaRig:
    """The arm, its gripper (a :class:`~tactree.sim.hands.HandRig` on the same model) and a block."""

    model: mujoco.MjModel
    data: mujoco.MjData
    gripper: HandRig
    block: str
    arm_setpoint: np.ndarray = field(init=False)
    """The seven joint servos' set-points [rad]."""

    def __post_init__(self) -> None:
        self._arm_act = np.array([self.model.actuator(f"panda/j{i + 1}").id for i in range(7)])
        self._arm_dof = np.array([self.model.joint(f"panda/j{i + 1}").dofadr[0] for i in range(7)])
        self._arm_qpos = np.array([self.model.joint(f"panda/j{i + 1}").qposadr[0] for i in range(7)])
        self._tcp = self.model.site("tcp").id
        self.arm_setpoint = self.data.qpos[self._arm_qpos].copy()
        self._down = self.data.site_xmat[self._tcp].reshape(3, 3).copy()
        self.data.ctrl[self._arm_act] = self.arm_setpoint

    def tcp(self) -> np.ndarray:
        """The tool-centre point (between the pads) in the world [m]."""
        return self.data.site_xpos[self._tcp].copy()

    def tcp_rotation(self) -> np.ndarray:
        return self.data.site_xmat[self._tcp].reshape(3, 3).copy()

    def tcp_velocity(self) -> np.ndarray:
        """The tool-centre point's linear velocity [m/s] (J q̇ from the joint encoders)."""
        jacp = np.zeros((3, self.model.nv))
        mujoco.mj_jacSite(self.model, self.data, jacp, None, self._tcp)
        return jacp @ self.data.qvel

    def command_velocity(self, linear: np.ndarray, dt: float) -> None:
        """Move the tool-centre point at ``linear`` [m/s] for ``dt`` [s], the gripper kept pointing down: damped least
        squares on the 6 × 7 Jacobian, integrated into the joint set-points within the joint limits."""
        jacp, jacr = np.zeros((3, self.model.nv)), np.zeros((3, self.model.nv))
        mujoco.mj_jacSite(self.model, self.data, jacp, jacr, self._tcp)
        jac = np.vstack([jacp, jacr])[:, self._arm_dof]
        rot = self.tcp_rotation()
        error = 0.5 * sum(np.cross(rot[:, k], self._down[:, k]) for k in range(3))
        twist = np.concatenate([np.asarray(linear, dtype=float), _ROTATION_GAIN * error])
        dq = jac.T @ np.linalg.solve(jac @ jac.T + _DAMPING**2 * np.eye(6), twist)
        self.arm_setpoint = np.clip(self.arm_setpoint + dq * dt, PANDA_LIMITS[:, 0], PANDA_LIMITS[:, 1])
        self.data.ctrl[self._arm_act] = self.arm_setpoint

    def hold_arm(self) -> None:
        """Keep the arm at its current set-points."""
        self.data.ctrl[self._arm_act] = self.arm_setpoint

    def block_pose(self) -> tuple[np.ndarray, np.ndarray]:
        """The block's position and rotation (ground truth: for the simulated teacher and the checks, not for trees)."""
        body = self.data.body("block")
        return body.xpos.copy(), body.xmat.reshape(3, 3).copy()

    def step(self, dt: float) -> None:
        """Advance the physics by ``dt`` [s]."""
        step_physics(self.model, self.data, dt)


def build_panda(block: str = "block", seed: int = 0) -> PandaRig:
    """The cell with ``block`` (a key of :data:`BLOCKS`) on the table, the arm in :data:`READY`, settled; ``seed``
    drives the taxels' noise."""
    if block not in BLOCKS:
        raise ValueError(f"unknown block `{block}`; choose one of {', '.join(BLOCKS)}")
    spec = hand_spec()
    world = spec.worldbody
    world.add_geom(name="table", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.6, 0.6, 0.02], pos=[0.4, 0, TABLE_TOP - 0.02],
                   rgba=[0.75, 0.7, 0.6, 1], friction=[0.5, 0.01, 0.001], contype=1, conaffinity=1)
    flange = _add_arm(spec, world)
    # the gripper's base z along the flange's, its fingers closing along world y in the ready pose
    mount = flange.add_body(name="gripper", pos=[0, 0, 0.035], quat=_quat_z(-np.pi / 4 + np.pi / 2), gravcomp=1.0)
    add_gripper(spec, mount)
    mount.add_site(name="tcp", pos=[0, 0, GRIPPER_PAD_HEIGHT])
    half = BLOCKS[block]
    body = world.add_body(name="block", pos=[BLOCK_AT[0], BLOCK_AT[1], TABLE_TOP + half[2]])
    body.add_freejoint(name="block")
    body.add_geom(name="block", type=mujoco.mjtGeom.mjGEOM_BOX, size=[half[1], half[0], half[2]],
                  mass=_WOOD_DENSITY * 8 * half[0] * half[1] * half[2], friction=[0.6, 0.01, 0.001], rgba=[0.85, 0.6, 0.3, 1],
                  contype=1, conaffinity=3)
    model = spec.compile()
    data = mujoco.MjData(model)
    for i, q in enumerate(READY):
        data.qpos[model.joint(f"panda/j{i + 1}").qposadr[0]] = q
    mujoco.mj_forward(model, data)
    actuators = np.array([model.actuator(f"{f}/slide").id for f in ("left", "right")])
    rig = PandaRig(model, data, HandRig("gripper", model, data, np.random.default_rng(seed), actuators=actuators), block)
    rig.step(0.3)
    return rig


def _add_arm(spec: mujoco.MjSpec, world: mujoco.MjsBody) -> mujoco.MjsBody:
    """The seven links from the DH table, each joint a position servo; returns the flange body."""
    parent = world.add_body(name="panda/link0", pos=[0, 0, TABLE_TOP])
    parent.add_geom(type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[0.07, 0.05, 0], pos=[0, 0, 0.05], rgba=[0.9, 0.9, 0.92, 1],
                    contype=0, conaffinity=0)
    for i, (a, d, alpha) in enumerate(PANDA_DH):
        offset = np.array([a, 0.0, 0.0]) + _rot_x(alpha) @ np.array([0.0, 0.0, d])
        if np.linalg.norm(offset) > 0:  # joints 2 and 6 share their predecessor's origin
            parent.add_geom(type=mujoco.mjtGeom.mjGEOM_CAPSULE, fromto=[0, 0, 0, *offset], size=[_LINK_RADIUS, 0, 0], mass=0.0,
                            rgba=[0.9, 0.9, 0.92, 1], contype=0, conaffinity=0)
        link = parent.add_body(name=f"panda/link{i + 1}", pos=offset.tolist(), quat=_quat_x(alpha), gravcomp=1.0)
        link.mass = 1.0
        link.inertia = [0.01, 0.01, 0.01]
        link.explicitinertial = True
        link.add_joint(name=f"panda/j{i + 1}", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, 0, 1], range=PANDA_LIMITS[i].tolist(),
                       damping=5.0, armature=0.1)
        act = spec.add_actuator(name=f"panda/j{i + 1}", target=f"panda/j{i + 1}", trntype=mujoco.mjtTrn.mjTRN_JOINT)
        act.set_to_position(kp=_ARM_KP, kv=_ARM_KV)
        parent = link
    parent.add_geom(type=mujoco.mjtGeom.mjGEOM_CAPSULE, fromto=[0, 0, 0, 0, 0, FLANGE_D], size=[_LINK_RADIUS, 0, 0], mass=0.0,
                    rgba=[0.9, 0.9, 0.92, 1], contype=0, conaffinity=0)
    return parent.add_body(name="panda/flange", pos=[0, 0, FLANGE_D], gravcomp=1.0)


def _rot_x(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def _quat_x(angle: float) -> list[float]:
    return [float(np.cos(angle / 2)), float(np.sin(angle / 2)), 0.0, 0.0]


def _quat_z(angle: float) -> list[float]:
    return [float(np.cos(angle / 2)), 0.0, 0.0, float(np.sin(angle / 2))]

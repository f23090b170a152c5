"""A hand over one object, for the reach-to-grasp data sets and trials of thesis ch. 7.

The hand (:mod:`tactree.sim.ubhand`'s UB-Hand-IV-like hand, or :mod:`tactree.sim.hands`'s AR10) is fixed palm down;
the object waits in its grasp region, weightless and held in place by a soft suspension (as if handed over and held
still), so that the fingers find it where the grasp type puts it. Joint angles are radians, in the order of
:data:`HAND_JOINTS`.

* :meth:`GraspRig.close` drives the joints to set-points and lets the servos stall where the fingers meet the object:
  how a data set's final posture is found on a real object.
* :meth:`GraspRig.execute` plays a joint trajectory on the servos and then judges the grasp by physics
  (:meth:`GraspRig.hold_test`): the suspension lets go and the object's weight comes on; it must stay in the hand,
  within :data:`HELD_WITHIN` of where it was, for :data:`HOLD_TIME`, as a lifted object must.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cache
from typing import Literal

import mujoco
import numpy as np

from tactree.sim.hands import FINGERS, add_ar10, hand_spec, step_physics
from tactree.sim.ubhand import DIGITS, JOINTS, add_ubhand

__all__ = ["GraspRig", "GraspObject", "GraspOutcome", "HAND_JOINTS", "HELD_WITHIN", "HOLD_TIME", "RigHand", "build_grasp_rig",
           "joint_ranges"]

RigHand = Literal["ubhand", "ar10"]
HAND_JOINTS: dict[str, tuple[str, ...]] = {"ubhand": JOINTS, "ar10": tuple(f"{f}/j{k}" for f in FINGERS["ar10"] for k in range(2))}
"""The actuated joints of each hand, in data-set order."""
HAND_DIGITS: dict[str, tuple[str, ...]] = {"ubhand": DIGITS, "ar10": FINGERS["ar10"]}
HELD_WITHIN = 0.01
"""How far the object may move in the hand once its weight is on and still count as held [m]."""
HOLD_TIME = 1.0
"""How long the hand must hold the object's weight [s]."""
_DOWN = [0.0, 1.0, 0.0, 0.0]
"""The palm's frame in the world: turned half a turn about x, so the side fingers curl toward faces the floor."""
_SUSPENSION = 60.0
"""Stiffness of the suspension along each axis while the object waits [N/m]: it gives way to a finger's push."""
_SUSPENSION_DAMPING = 1.0
_SETTLE_SPEED = 0.02
"""Joint speed under which a closing hand counts as settled [rad/s]."""


@dataclass(frozen=True)
class GraspObject:
    """The object of a grasp type: its shape, MuJoCo half sizes [m] (sphere: radius; cylinder: radius, half length;
    box: half extents), where its centre is in the palm's frame [m], its orientation there (a quaternion), its mass."""

    shape: Literal["sphere", "cylinder", "box"]
    size: tuple[float, ...]
    at: tuple[float, float, float]
    quat: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)
    mass: float = 0.1
    friction: float = 0.8


@dataclass(frozen=True)
class GraspOutcome:
    """How a played grasp went, by physics."""

    held: bool
    """The object stayed within :data:`HELD_WITHIN` for :data:`HOLD_TIME` under its weight."""
    drift_mm: float
    """How far it moved in the hand once its weight came on [mm]."""
    force: float
    """Sum of the contact normal forces on it at the end [N]."""
    digits: int
    """Digits touching it at the end."""
    pushed_mm: float = 0.0
    """How far the closing fingers pushed the waiting object from its place before its weight came on [mm]: a
    finger that arrives early or off its path shoves it."""
    contact_at: float | None = None
    """When a finger first touched it, from the trajectory's start [s]."""


class GraspRig:
    """The hand, palm down, and the object waiting in its grasp region."""

    def __init__(self, hand: RigHand, obj: GraspObject, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        self.hand, self.object = hand, obj
        self.model, self.data = model, data
        self.joints = HAND_JOINTS[hand]
        self._qpos = np.array([model.joint(j).qposadr[0] for j in self.joints])
        self._dof = np.array([model.joint(j).dofadr[0] for j in self.joints])
        self._act = np.array([model.actuator(j).id for j in self.joints])
        self._range = model.jnt_range[[model.joint(j).id for j in self.joints]].copy()
        self._body = model.body("object").id
        self._slides = np.array([model.joint(f"object/{a}").id for a in "xyz"])
        self._palm = model.body("palm").id
        digits = HAND_DIGITS[hand]
        self._digit_of = {}
        for g in range(model.ngeom):
            name = model.geom(g).name
            if "/" in name and name.split("/")[0] in digits:
                self._digit_of[g] = name.split("/")[0]
        self._geom = model.geom("object").id
        self._object_joints = [model.joint(f"object/{a}").id for a in ("x", "y", "z", "turn")]
        self._waiting = (model.body_gravcomp[self._body], model.jnt_stiffness[self._slides].copy())

    @property
    def ranges(self) -> np.ndarray:
        """Each actuated joint's range [rad], shape (joints, 2)."""
        return self._range.copy()

    def reset_object(self) -> None:
        """Put the object back where it waits, weightless on its suspension, as it was before :meth:`hold_test` let it go."""
        self.model.body_gravcomp[self._body], stiffness = self._waiting[0], self._waiting[1]
        self.model.jnt_stiffness[self._slides] = stiffness
        for j in self._object_joints:
            adr, dof = self.model.jnt_qposadr[j], self.model.jnt_dofadr[j]
            width = 4 if self.model.jnt_type[j] == mujoco.mjtJoint.mjJNT_BALL else 1
            self.data.qpos[adr:adr + width] = self.model.qpos0[adr:adr + width]
            self.data.qvel[dof:dof + (3 if width == 4 else 1)] = 0.0

    def angles(self) -> np.ndarray:
        """The actuated joints' angles [rad]."""
        return self.data.qpos[self._qpos].copy()

    def command(self, q: Sequence[float] | np.ndarray) -> None:
        """Set the servos' set-points [rad], within each joint's range."""
        self.data.ctrl[self._act] = np.clip(np.asarray(q, dtype=float), self._range[:, 0], self._range[:, 1])

    def place(self, q: Sequence[float] | np.ndarray) -> None:
        """Put the hand at posture ``q`` at rest, its servos holding it there, and the object back where it waits."""
        self.reset_object()
        self.data.qpos[self._qpos] = q
        self.data.qvel[:] = 0.0
        self.command(q)
        mujoco.mj_forward(self.model, self.data)
        self._couple()

    def step(self, duration: float) -> None:
        """Advance the physics by ``duration`` [s]."""
        step_physics(self.model, self.data, duration)

    def close(self, targets: np.ndarray, duration: float = 1.5) -> np.ndarray:
        """Drive the servos to ``targets`` and let the fingers stall where they meet the object (at most
        ``duration``); returns the joint angles where the hand came to rest."""
        self.command(targets)
        t = 0.0
        while t < duration:
            self.step(0.05)
            t += 0.05
            if t > 0.3 and np.abs(self.data.qvel[self._dof]).max() < _SETTLE_SPEED:
                break
        return self.angles()

    def object_in_palm(self) -> np.ndarray:
        """The object's centre in the palm's frame [m]."""
        rot = self.data.xmat[self._palm].reshape(3, 3)
        return rot.T @ (self.data.xpos[self._body] - self.data.xpos[self._palm])

    def contact(self) -> tuple[float, set[str]]:
        """The summed normal force on the object [N] and the digits touching it."""
        force, touching = 0.0, set()
        wrench = np.zeros(6)
        for i in range(self.data.ncon):
            c = self.data.contact[i]
            other = c.geom2 if c.geom1 == self._geom else c.geom1 if c.geom2 == self._geom else None
            if other is None:
                continue
            mujoco.mj_contactForce(self.model, self.data, i, wrench)
            force += abs(wrench[0])
            if other in self._digit_of:
                touching.add(self._digit_of[other])
        return force, touching

    def hold_test(self, duration: float = HOLD_TIME) -> GraspOutcome:
        """Let the suspension go and the object's weight come on; judge whether the hand holds it for ``duration``.
        The object stays released until :meth:`place` puts it back."""
        start = self.object_in_palm()
        self.model.body_gravcomp[self._body] = 0.0
        self.model.jnt_stiffness[self._slides] = 0.0
        drift = 0.0
        t = 0.0
        while t < duration:
            self.step(0.02)
            t += 0.02
            drift = max(drift, float(np.linalg.norm(self.object_in_palm() - start)))
        force, touching = self.contact()
        return GraspOutcome(drift < HELD_WITHIN, round(drift * 1e3, 2), round(force, 3), len(touching))

    def execute(self, trajectory: np.ndarray, rate: float) -> GraspOutcome:
        """Play ``trajectory`` (samples × joints [rad], at ``rate`` Hz) from its first posture, settle on its last, and
        judge the grasp (:meth:`hold_test`)."""
        trajectory = np.asarray(trajectory, dtype=float)
        self.place(trajectory[0])
        start = self.object_in_palm()
        pushed, touched = 0.0, None
        for k, q in enumerate(trajectory):
            self.command(q)
            self.step(1.0 / rate)
            pushed = max(pushed, float(np.linalg.norm(self.object_in_palm() - start)))
            if touched is None and self.contact()[1]:
                touched = (k + 1) / rate
        self.step(0.3)
        held = self.hold_test()
        return GraspOutcome(held.held, held.drift_mm, held.force, held.digits, round(pushed * 1e3, 2), touched)

    def _couple(self) -> None:
        """Let the coupled joints settle onto their drivers after :meth:`place` (50 physics steps)."""
        for _ in range(50):
            mujoco.mj_step(self.model, self.data)


def build_grasp_rig(hand: RigHand, obj: GraspObject) -> GraspRig:
    """The rig of ``hand`` with ``obj`` waiting where the grasp type puts it, the hand open."""
    spec = hand_spec()
    spec.option.impratio = 10.0
    spec.option.noslip_iterations = 10  # the soft contacts' creep under a steady load is numerical, not the grip's
    mount = spec.worldbody.add_body(name="mount", pos=[0, 0, 0.3], quat=_DOWN)
    (add_ubhand if hand == "ubhand" else add_ar10)(spec, mount)
    rot = np.zeros(9)
    mujoco.mju_quat2Mat(rot, np.asarray(_DOWN))
    where = np.array([0, 0, 0.3]) + rot.reshape(3, 3) @ np.asarray(obj.at)
    quat = np.zeros(4)
    mujoco.mju_mulQuat(quat, np.asarray(_DOWN), np.asarray(obj.quat))
    body = spec.worldbody.add_body(name="object", pos=where.tolist(), quat=quat.tolist(), gravcomp=1.0)
    for axis, direction in zip("xyz", np.eye(3), strict=True):
        body.add_joint(name=f"object/{axis}", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=direction.tolist(),
                       stiffness=_SUSPENSION, damping=_SUSPENSION_DAMPING)
    body.add_joint(name="object/turn", type=mujoco.mjtJoint.mjJNT_BALL, damping=0.002)
    shape = {"sphere": mujoco.mjtGeom.mjGEOM_SPHERE, "cylinder": mujoco.mjtGeom.mjGEOM_CYLINDER, "box": mujoco.mjtGeom.mjGEOM_BOX}[obj.shape]
    size = list(obj.size) + [0.0] * (3 - len(obj.size))
    body.add_geom(name="object", type=shape, size=size, mass=obj.mass, friction=[obj.friction, 0.01, 0.001],
                  rgba=[0.85, 0.85, 0.2, 1], contype=1, conaffinity=2, condim=4)
    model = spec.compile()
    data = mujoco.MjData(model)
    rig = GraspRig(hand, obj, model, data)
    rig.place(np.zeros(len(rig.joints)))
    return rig


def joint_ranges(hand: RigHand) -> np.ndarray:
    """Each actuated joint's range in ``hand``'s model [rad], shape (joints, 2) (the model is built once per hand)."""
    return _ranges(hand).copy()


@cache
def _ranges(hand: RigHand) -> np.ndarray:
    return build_grasp_rig(hand, GraspObject("sphere", (0.01,), (0.0, 0.0, 0.5))).ranges

"""A UB-Hand-IV-like 15-DoF anthropomorphic hand in MuJoCo, built with MjSpec (the first hand of thesis ch. 7).

The UB Hand IV (Melchiorri et al., "Development of the UB Hand IV", IEEE RAM 2013; Ficuciello et al. 2012) is a
human-sized hand of five digits with 15 actuated joints, three per digit; the thesis drives a Simulink model of it.
What this model takes from it, and what it chooses itself:

* **Kinematics (from the published description).** Each long finger has an ab/adduction joint and a flexion joint at
  the knuckle (MCP) and a flexion joint at the middle phalanx (PIP) whose distal joint (DIP) follows it, coupled at
  :data:`DIP_COUPLING` as the UB Hand IV's tendons couple them: three actuated, four in all. The thumb has an
  opposition rotation and an ab/adduction at its base (CMC) and a flexion at MCP with its IP joint coupled.
* **Sizes (chosen).** Link lengths are those of an adult hand (a 90 mm palm, index phalanges 45 / 25 / 20 mm, …,
  :data:`LINKS`), since the UB Hand IV is human-sized; joint ranges are a human's (:data:`RANGES`).
* **Actuation (chosen).** Each actuated joint is a position servo (``kp`` :data:`_KP`) whose torque saturates at
  :data:`_TORQUE`, as a tendon's motor does: a finger that meets an object stops there, and the set-point past the
  contact is what squeezes.

The palm's frame: x along the fingers, y across the palm toward the thumb, z out of the palm (the side fingers curl
toward). Joint angles are in radians; :data:`JOINTS` names the 15 actuated ones in the order of the data sets.
"""

from __future__ import annotations

import mujoco
import numpy as np

__all__ = ["add_ubhand", "JOINTS", "DIGITS", "LINKS", "RANGES", "DIP_COUPLING", "OPEN"]

DIGITS = ("thumb", "index", "middle", "ring", "little")
LINKS: dict[str, tuple[float, float, float]] = {
    "thumb": (0.045, 0.032, 0.027), "index": (0.045, 0.025, 0.020), "middle": (0.050, 0.030, 0.022),
    "ring": (0.047, 0.028, 0.021), "little": (0.038, 0.020, 0.018)}
"""Link lengths per digit [m]: metacarpal (thumb) or proximal, then the next two phalanges."""
_BASES: dict[str, tuple[float, float, float]] = {
    "thumb": (0.020, 0.032, 0.005), "index": (0.090, 0.027, 0.0), "middle": (0.092, 0.009, 0.0),
    "ring": (0.088, -0.009, 0.0), "little": (0.080, -0.027, 0.0)}
"""Where each digit's first joint is in the palm's frame [m]."""
_THUMB_DIRECTION = np.array([0.6, 0.8, 0.0])
"""The open thumb's direction in the palm's frame: forward and out, in the palm's plane."""
RANGES: dict[str, tuple[tuple[float, float], tuple[float, float], tuple[float, float]]] = {
    "thumb": ((0.0, 1.6), (-0.3, 0.9), (0.0, 1.3)),
    "index": ((-0.3, 0.3), (-0.2, 1.6), (0.0, 1.8)), "middle": ((-0.3, 0.3), (-0.2, 1.6), (0.0, 1.8)),
    "ring": ((-0.3, 0.3), (-0.2, 1.6), (0.0, 1.8)), "little": ((-0.3, 0.3), (-0.2, 1.6), (0.0, 1.8))}
"""The three actuated joints' ranges per digit [rad]: thumb (opposition, ab/adduction, MCP flexion), fingers
(ab/adduction, MCP flexion, PIP flexion)."""
DIP_COUPLING = 0.8
"""DIP (IP for the thumb: 1.0) angle per PIP (MCP) angle, the tendons' coupling."""
_THUMB_IP_COUPLING = 1.0
JOINTS = tuple(f"{d}/{j}" for d in DIGITS for j in (("rot", "abd", "mcp") if d == "thumb" else ("abd", "mcp", "pip")))
"""The actuated joints, in data-set order."""
OPEN = np.zeros(len(JOINTS))
"""The open hand: every joint at zero, fingers straight along the palm's x, the thumb out in its plane."""
_RADIUS = 0.009
_KP, _KV, _TORQUE = 2.0, 0.05, 0.35
"""Servo stiffness [N·m/rad], damping [N·m·s/rad] and torque limit [N·m] of each actuated joint."""
_TIP_FRICTION = (1.0, 0.01, 0.001)


def add_ubhand(spec: mujoco.MjSpec, parent: mujoco.MjsBody) -> mujoco.MjsBody:
    """The hand's palm under ``parent`` with its five digits, their servos and couplings; returns the palm."""
    palm = parent.add_body(name="palm", pos=[0, 0, 0])
    palm.add_geom(name="palm", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.045, 0.042, 0.012], pos=[0.045, 0.0, -0.012],
                  rgba=[0.25, 0.25, 0.3, 1], friction=list(_TIP_FRICTION), contype=2, conaffinity=1, mass=0.3)
    for digit in DIGITS:
        _add_digit(spec, palm, digit)
    return palm


def _add_digit(spec: mujoco.MjSpec, palm: mujoco.MjsBody, digit: str) -> None:
    """One digit: three links, its three actuated joints and the coupled last one."""
    lengths, ranges = LINKS[digit], RANGES[digit]
    if digit == "thumb":
        direction = _THUMB_DIRECTION / np.linalg.norm(_THUMB_DIRECTION)
        first = (("rot", [1.0, 0.0, 0.0], ranges[0]), ("abd", [0.0, 0.0, -1.0], ranges[1]))
        coupling = _THUMB_IP_COUPLING
    else:
        direction = np.array([1.0, 0.0, 0.0])
        first = (("abd", [0.0, 0.0, 1.0], ranges[0]),)
        coupling = DIP_COUPLING
    flex_axis = np.cross(direction, [0.0, 0.0, 1.0])  # rotating ``direction`` toward the palm's z
    flex_names = ("mcp", "ip_prox", "ip") if digit == "thumb" else ("mcp", "pip", "dip")
    base = palm.add_body(name=f"{digit}/base", pos=list(_BASES[digit]))
    for name, axis, rng in first:
        base.add_joint(name=f"{digit}/{name}", type=mujoco.mjtJoint.mjJNT_HINGE, axis=axis, range=list(rng),
                       damping=0.02, armature=1e-4)
    body = base
    for k, length in enumerate(lengths):
        if k > 0 or digit != "thumb":
            flex = flex_names[k] if digit != "thumb" else ("mcp", "ip")[k - 1]
            rng = {"mcp": ranges[2] if digit == "thumb" else ranges[1], "pip": ranges[2]}.get(flex)
            if rng is None:  # the coupled last joint
                rng = (0.0, float(ranges[2][1] * coupling))
            body.add_joint(name=f"{digit}/{flex}", type=mujoco.mjtJoint.mjJNT_HINGE, axis=flex_axis.tolist(), range=list(rng),
                           damping=0.02, armature=1e-4)
        body.add_geom(name=f"{digit}/link{k}", type=mujoco.mjtGeom.mjGEOM_CAPSULE, fromto=[0, 0, 0, *(direction * (length - _RADIUS))],
                      size=[_RADIUS, 0, 0], mass=0.015, rgba=[0.6, 0.6, 0.65, 1], friction=list(_TIP_FRICTION), contype=2, conaffinity=1)
        body = body.add_body(name=f"{digit}/link{k + 1}", pos=(direction * length).tolist())
    body.add_geom(name=f"{digit}/tip", type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[_RADIUS, 0, 0], mass=0.002,
                  friction=list(_TIP_FRICTION), rgba=[0.9, 0.5, 0.2, 1], contype=2, conaffinity=1)
    last, driver = (f"{digit}/ip", f"{digit}/mcp") if digit == "thumb" else (f"{digit}/dip", f"{digit}/pip")
    couple = spec.add_equality(name=f"{digit}/coupling", type=mujoco.mjtEq.mjEQ_JOINT, name1=last, name2=driver)
    couple.data[:5] = [0.0, coupling, 0.0, 0.0, 0.0]
    for joint in JOINTS:
        if joint.startswith(f"{digit}/"):
            act = spec.add_actuator(name=joint, target=joint, trntype=mujoco.mjtTrn.mjTRN_JOINT)
            act.set_to_position(kp=_KP, kv=_KV)
            act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
            act.forcerange = [-_TORQUE, _TORQUE]

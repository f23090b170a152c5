"""The two end effectors of the harness cell, built onto an arm's flange.

* The routing arm's parallel gripper with the sensorized finger of §3.3.2: a
  compliant pad over a 6×2 taxel array (3.55 mm pitch, ≈ 22.6 × 8.4 mm²) and
  a time-of-flight sensor between two "fingernail" teeth at the fingertip,
  looking across the gap at the other finger; the second finger is passive,
  with a sprung hook at its tip that closes the gap under wires held loosely
  between the fingers (so they slide through without dropping out).
  One force-limited position servo drives both fingers through a joint
  coupling (the squeeze is set per command), so grasps self-centre.
* The taping gun of §3.3.6 on the other arm: a housing and a C-shaped rotor
  around a mouth that the wire bundle enters.

Frames: the flange's z points out of the tool; the tool-centre site ``tcp``
lies on that axis (between the finger pads, or in the gun's mouth), with its
y axis along the fingers' closing direction.
"""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from tactree.backend import FINGERTIP_DEPTH, TOF_HEIGHT
from tactree.sim.ur5e import ENV_COLLISION, WIRE_COLLISION

__all__ = ["GripperParts", "GunParts", "add_gripper", "add_taping_gun", "tool_tcp", "PAD_HALF", "FINGER_STROKE"]

PAD_HALF = np.array([0.0042, 0.0015, 0.0113])
"""Half sizes of the tactile pad [m]: 8.4 mm across, 3 mm thick, 22.6 mm along the finger (§3.3.2)."""
FINGER_STROKE = 0.0425
"""Travel of each finger [m]: the gripper opens to 85 mm."""
PAD_FRICTION = 0.7
"""Pad friction: with 20 N squeeze on each side a held part slips at 2·0.7·20 = 28 N, the pull-test slip of Fig. 3.4."""
HOOK_PROUD = 0.003
"""How far the passive finger's sprung fingertip hook stands proud of its pad [m]: on wires held in the 3 mm slide
gap of :mod:`tactree.skills.bundle_grasp` it closes the channel under them, so a pull toward the fingertips cannot
drag them out; a part squeezed between the pads pushes it flush."""
HOOK_SPRING = 200.0
"""Stiffness of the hook's return spring [N/m]."""
HOOK_PRELOAD = 1.0
"""Force holding the hook out [N], 1.6 N when pushed flush: weak enough not to tilt a squeezed housing (3 N and more
broke every insertion)."""
HOOK_RAMP = np.radians(25.0)
"""Slope of the hook's top face, down toward the *other* finger: a wire pressing on it pushes it in against the weak
spring with 0.42 of the press. The opposite slope, which would push wires out, routes no better in the simulation
(docs/notes/routing.md)."""
HOOK_HALF_LENGTH = 0.006
"""Half length of the hook along the wires [m]: the whole width of the finger."""
COUPLING_SOLIMP = (0.99, 0.999, 0.0005, 0.5, 2.0)
"""Impedance of the joint coupling between the fingers: near-rigid, as a linkage is. With MuJoCo's default
(0.9, 0.95, 1 mm) a 20 N squeeze let the passive finger lag the driven one by 1.9 mm, so every part sat 0.9 mm off
the tool centre toward the sensorized finger, a bias that used up most of a holder's 0.4 mm clearance and 1 mm
lead-in. Now the lag is 0.2 mm (``test_a_grasp_centres_the_part_between_the_fingers``)."""
FINGER_KP = 10000.0
"""Finger servo stiffness [N/m]: 4 mm of squeeze error reaches twice the usual 20 N force limit (it drives both fingers)."""

_PALM_LENGTH = 0.06
_FINGER_LENGTH = 0.062
_PAD_CENTRE = _FINGER_LENGTH - FINGERTIP_DEPTH
"""The pad ends 2.7 mm short of the fingertip, where the fingernail teeth are."""
_GUN_MOUTH_Z = 0.13
"""Height of the taping gun's mouth (its TCP) over the flange [m]."""
_GRIP = ENV_COLLISION
_GRIP_AFFINITY = ENV_COLLISION | WIRE_COLLISION


@dataclass(frozen=True)
class GripperParts:
    """Names in the built model and the TCP in the flange frame."""

    joints: tuple[str, str]
    actuator: str
    pad_geom: str
    tof_site: str
    tcp_pos: np.ndarray


@dataclass(frozen=True)
class GunParts:
    rotor_actuator: str
    mouth_site: str
    tcp_pos: np.ndarray


def add_gripper(spec: mujoco.MjSpec, flange: mujoco.MjsBody, prefix: str, friction_scale: float = 1.0) -> GripperParts:
    """The parallel gripper with the sensorized finger on ``+y`` and the passive finger on ``−y``."""
    palm = flange.add_body(name=f"{prefix}/palm", pos=[0, 0, 0])
    palm.add_geom(name=f"{prefix}/palm_geom", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.03, 0.05, _PALM_LENGTH / 2], pos=[0, 0, _PALM_LENGTH / 2],
                  mass=0.6, contype=_GRIP, conaffinity=_GRIP_AFFINITY, rgba=[0.2, 0.2, 0.22, 1])
    joints = []
    pad_geom = tof_site = ""
    for side, sign in (("finger_a", 1.0), ("finger_b", -1.0)):
        finger = palm.add_body(name=f"{prefix}/{side}", pos=[0, 0, _PALM_LENGTH])
        joint = finger.add_joint(name=f"{prefix}/{side}", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0, sign, 0], range=[0, FINGER_STROKE],
                                 damping=5.0, armature=0.01)
        joint.limited = mujoco.mjtLimited.mjLIMITED_TRUE
        # The finger's inner face is the plane y = 0 of its body: the gripper width is the sum of both joints.
        finger.add_geom(name=f"{prefix}/{side}_bone", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.006, 0.004, _FINGER_LENGTH / 2],
                        pos=[0, sign * (2 * PAD_HALF[1] + 0.004), _FINGER_LENGTH / 2], mass=0.05, contype=_GRIP,
                        conaffinity=_GRIP_AFFINITY, rgba=[0.25, 0.25, 0.3, 1])
        pad = finger.add_geom(name=f"{prefix}/{side}_pad", type=mujoco.mjtGeom.mjGEOM_BOX, size=PAD_HALF,
                              pos=[0, sign * PAD_HALF[1], _PAD_CENTRE], mass=0.005, contype=_GRIP, conaffinity=_GRIP_AFFINITY,
                              friction=[PAD_FRICTION * friction_scale, 0.01, 0.0005], priority=2, condim=4,
                              solref=[0.004, 1.0], solimp=[0.95, 0.99, 0.001, 0.5, 2], rgba=[0.9, 0.9, 0.85, 1])
        if sign > 0:  # the fingernail teeth at the tip, 0.3 mm behind the pad's surface, the ToF between them
            for k, x in enumerate((-0.003, 0.003)):
                finger.add_geom(name=f"{prefix}/{side}_nail{k}", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.001, 0.002, 0.00135],
                                pos=[x, sign * 0.0023, _FINGER_LENGTH - 0.00135], mass=0.001, contype=_GRIP, conaffinity=_GRIP_AFFINITY,
                                friction=[0.3, 0.005, 0.0001], rgba=[0.3, 0.3, 0.35, 1])
        else:
            _add_hook(finger, prefix, side, sign)
        joints.append(joint.name)
        if sign > 0:
            pad_geom = pad.name
            # The VL6180X sits between the teeth and looks across the gap (its x axis) at the other finger.
            site = finger.add_site(name=f"{prefix}/tof", pos=[0, 0.0003, _FINGER_LENGTH - TOF_HEIGHT], quat=[np.cos(-np.pi / 4), 0, 0, np.sin(-np.pi / 4)])
            tof_site = site.name
    # One force-limited servo drives finger a; finger b follows through a joint coupling, as a parallel
    # gripper's linkage does, so a grasp centres the part between the fingers (COUPLING_SOLIMP).
    spec.add_equality(name=f"{prefix}/finger_coupling", type=mujoco.mjtEq.mjEQ_JOINT, name1=joints[1], name2=joints[0],
                      objtype=mujoco.mjtObj.mjOBJ_JOINT, data=[0, 1] + [0] * 10, solref=[0.004, 1.0], solimp=list(COUPLING_SOLIMP))
    act = spec.add_actuator(name=f"{prefix}/fingers", target=joints[0], trntype=mujoco.mjtTrn.mjTRN_JOINT)
    act.set_to_position(kp=FINGER_KP, kv=40.0)
    act.forcerange = [-40.0, 40.0]
    act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
    act.ctrlrange = [0, FINGER_STROKE]
    act.ctrllimited = mujoco.mjtLimited.mjLIMITED_TRUE
    tcp = tool_tcp("gripper")
    flange.add_site(name=f"{prefix}/tcp", pos=tcp)
    return GripperParts((joints[0], joints[1]), act.name, pad_geom, tof_site, tcp)


def _add_hook(finger: mujoco.MjsBody, prefix: str, side: str, sign: float) -> None:
    """The passive finger's fingertip hook: a plate under the pad on a sprung slide, HOOK_PROUD proud of the pad."""
    hook = finger.add_body(name=f"{prefix}/{side}_hook", pos=[0, 0, _FINGER_LENGTH - 0.00135])
    joint = hook.add_joint(name=f"{prefix}/{side}_hook", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0, sign, 0], range=[0, HOOK_PROUD],
                           stiffness=[HOOK_SPRING, 0, 0], springref=-HOOK_PRELOAD / HOOK_SPRING, damping=[2.0, 0, 0], armature=0.001,
                           solref_limit=[0.008, 1.0], solimp_limit=[0.95, 0.99, 0.0005, 0.5, 2])
    joint.limited = mujoco.mjtLimited.mjLIMITED_TRUE
    tilt = [np.cos(HOOK_RAMP / 2), np.sin(HOOK_RAMP / 2), 0.0, 0.0]
    hook.add_geom(name=f"{prefix}/{side}_hook", type=mujoco.mjtGeom.mjGEOM_BOX, size=[HOOK_HALF_LENGTH, 0.0025, 0.00135],
                  pos=[0, sign * (0.0025 - HOOK_PROUD), 0], quat=tilt, mass=0.02, contype=_GRIP, conaffinity=_GRIP_AFFINITY,
                  friction=[0.3, 0.005, 0.0001], condim=3, solref=[0.004, 1.0], rgba=[0.3, 0.3, 0.35, 1])


def add_taping_gun(spec: mujoco.MjSpec, flange: mujoco.MjsBody, prefix: str) -> GunParts:
    """The taping gun (under 0.5 kg, §3.3.6): a housing, and a C-shaped rotor turning about the mouth's axis (tool x)."""
    gun = flange.add_body(name=f"{prefix}/gun", pos=[0, 0, 0])
    gun.add_geom(name=f"{prefix}/gun_housing", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.025, 0.035, 0.05], pos=[0, 0, 0.05], mass=0.35,
                 contype=_GRIP, conaffinity=ENV_COLLISION, rgba=[0.15, 0.35, 0.6, 1])
    mouth_z = _GUN_MOUTH_Z
    for k, y in enumerate((-0.022, 0.022)):  # the two cheeks of the C around the mouth (no contact: wires slide in)
        gun.add_geom(name=f"{prefix}/gun_cheek{k}", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.012, 0.004, 0.03], pos=[0, y, mouth_z - 0.005],
                     mass=0.03, contype=0, conaffinity=0, rgba=[0.15, 0.35, 0.6, 1])
    rotor = gun.add_body(name=f"{prefix}/rotor", pos=[0, 0, mouth_z])
    rotor.add_joint(name=f"{prefix}/rotor", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[1, 0, 0], damping=0.01, armature=0.001)
    rotor.add_geom(name=f"{prefix}/rotor_ring", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[0.018, 0.003, 0], quat=[np.cos(np.pi / 4), 0, np.sin(np.pi / 4), 0],
                   mass=0.02, contype=0, conaffinity=0, rgba=[0.9, 0.9, 0.9, 0.6])
    act = spec.add_actuator(name=f"{prefix}/rotor", target=f"{prefix}/rotor", trntype=mujoco.mjtTrn.mjTRN_JOINT)
    act.set_to_position(kp=2.0, kv=0.05)
    tcp = tool_tcp("taping_gun")
    site = flange.add_site(name=f"{prefix}/tcp", pos=tcp)
    return GunParts(act.name, site.name, tcp)


def tool_tcp(tool: str) -> np.ndarray:
    """The tool centre point of ``tool`` (``gripper``: the pad centre; ``taping_gun``: its mouth) in the flange frame [m]."""
    z = _PALM_LENGTH + _PAD_CENTRE if tool == "gripper" else _GUN_MOUTH_Z
    return np.array([0.0, 0.0, z])

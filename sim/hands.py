"""The two hands of thesis ch. 5 in MuJoCo, each with its test object (§5.4.1), driven in joint velocity.

* **AR10-like anthropomorphic hand**: five fingers of two joints, servo units from 7900 (open) to 2500 (closed);
  3-axis fingertip force sensors (Optoforce OMD-20SE-40N: ±40 N, noisy) on thumb, index and middle. The thumb
  opposes index and middle for a tripodal grasp of a 6 cm plastic ball hung at a fixed place (a stiff suspension
  lets it give a few millimetres, as on a fishing line).
* **Robotiq-2F-85-like parallel gripper**: command 0 (open, 85 mm) to 255 (closed), with a 5 × 5 optoelectronic
  taxel pad on each finger that reads volts, closing on a 3 cm plastic cylinder held at a fixed place.

Both are position servos whose set-point a joint-velocity command integrates, which is how the synergy law
Q̇ = Λ S_G σ (Eq. 5.7) drives them. The grip force then grows with the set-point past contact, through the servo's
stiffness in series with the soft fingertip (the spring–damper contact of §5.3.1). The AR10's joints have
Coulomb friction and soft servos, so a finger lags its set-point (by about half of a 0.13 rad step after 0.5 s,
gravity included): the force goes on rising after the command stops.

Models, not the real devices: link lengths, servo stiffness, friction and the taxels' response are chosen to give
forces in the thesis's range (0–3 N on the AR10's thumb, 0–3 V on the gripper's pad) and are stated below.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import mujoco
import numpy as np

from tactree.cell import GRIPPER_PAD_TAXELS, SENSED, HandKind, features_of

__all__ = ["HandRig", "build_hand", "hand_spec", "step_physics", "add_gripper", "add_ar10", "AR10_GRASP_POINT", "GRIPPER_PAD_HEIGHT", "joint_fingers", "FINGERS", "AR10_OPEN", "AR10_CLOSED", "GRIPPER_OPEN", "GRIPPER_CLOSED",
           "SENSOR_RANGE", "FORCE_NOISE", "TAXEL_NOISE", "PAD_NORMAL", "PAD_PITCH"]

AR10_OPEN, AR10_CLOSED = 7900.0, 2500.0
"""AR10 servo positions of the open and the closed hand [servo units] (§5.4.2)."""
GRIPPER_OPEN, GRIPPER_CLOSED = 0.0, 255.0
"""Gripper commands of the open and the closed gripper (§5.4.2)."""
SENSOR_RANGE = 40.0
"""Range of the fingertip force sensors [N]."""
FORCE_NOISE = 0.01
"""Noise of the fingertip force sensors (standard deviation per axis) [N]."""
PAD_NORMAL = (0.0, 1.0, 0.0)
"""The fingertip force sensor's normal axis in its own frame (the distal link's, z along the finger): the pad side,
toward which the finger curls (the thumb's pad faces −y, the others' +y)."""
TAXEL_NOISE = 0.005
"""Noise of one taxel [V]."""
TIMESTEP = 0.001
"""Physics step [s]."""

# AR10 geometry and servo [m, rad, N·m]
_PROXIMAL, _DISTAL, _FINGER_RADIUS = 0.05, 0.04, 0.008
_JOINT_RANGE = (1.4, 1.2)
"""Travel of the proximal and distal joints from open to closed [rad]."""
_AR10_KP, _AR10_KV, _AR10_TORQUE = 0.2, 0.01, 0.5
_AR10_FRICTION = 0.006
"""Coulomb friction in each AR10 joint's transmission [N·m]."""
_BALL_RADIUS = 0.03
AR10_GRASP_POINT = (0.0, 0.046, _PROXIMAL + 0.03)
"""Where the AR10's tripod closes, in the palm's frame [m]: 46 mm from each finger's axis, 30 mm past the proximal
links (the hung ball's centre)."""
_SUSPENSION = (400.0, 400.0, 4000.0)
"""Stiffness of the object's suspension along x, y and z [N/m]: a line swings sideways and hardly stretches."""
_FINGERTIP_SOLREF = (0.01, 1.0)
# Gripper geometry and servo [m, N]
_STROKE = 0.0425
"""Travel of each gripper finger from open to closed [m]."""
_PAD = (0.011, 0.011, 0.003)
"""Half sizes of a taxel pad: along the closing direction's normal plane, and its thickness [m]."""
_TAXELS = GRIPPER_PAD_TAXELS
PAD_PITCH = 2 * _PAD[0] / _TAXELS
"""Centre distance of a gripper pad's taxels [m]."""
_TAXEL_SPREAD = 0.003
"""Width of the elastomer's spread of a contact over the taxels [m]."""
_TAXEL_VOLTS, _TAXEL_SATURATION = 3.3, 4.0
"""A taxel reads V = 3.3 (1 − exp(−f / 4 N))."""
_GRIPPER_KP, _GRIPPER_KV, _GRIPPER_FORCE = 900.0, 20.0, 60.0
_CYLINDER_RADIUS, _CYLINDER_HALF = 0.015, 0.04
_PAD_SOLREF = (0.01, 1.0)
GRIPPER_PAD_HEIGHT = 0.03
"""Height of the gripper pads' centres over its base [m]."""

FINGERS = {"ar10": ("thumb", "index", "middle", "ring", "little"), "gripper": ("left", "right")}


def joint_fingers(kind: HandKind) -> np.ndarray:
    """For each joint, the sensorized finger whose gain it takes (unsensed fingers take the last sensorized one's)."""
    sensed = SENSED[kind]
    joints_per_finger = 2 if kind == "ar10" else 1
    return np.repeat([sensed.index(f) if f in sensed else len(sensed) - 1 for f in FINGERS[kind]], joints_per_finger)


@dataclass
class HandRig:
    """A hand and its object in MuJoCo. Positions and velocities are in the device's units: servo units (AR10)
    or command units (gripper); the synergy S_G = open − closed per joint (§5.3.2)."""

    kind: HandKind
    model: mujoco.MjModel
    data: mujoco.MjData
    rng: np.random.Generator
    actuators: np.ndarray | None = None
    """The model's actuators that are this hand's joints (default: all of them; a gripper on an arm shares its model)."""
    setpoint: np.ndarray = field(init=False)
    """The servos' set-points [units], one per joint (AR10: thumb, index, middle, ring, little × proximal, distal)."""

    def __post_init__(self) -> None:
        if self.actuators is None:
            self.actuators = np.arange(self.model.nu)
        self.setpoint = np.full(self.joints, self.open_units)
        self._apply()

    @property
    def open_units(self) -> float:
        return AR10_OPEN if self.kind == "ar10" else GRIPPER_OPEN

    @property
    def closed_units(self) -> float:
        return AR10_CLOSED if self.kind == "ar10" else GRIPPER_CLOSED

    @property
    def joints(self) -> int:
        return len(self.actuators)

    @property
    def fingers(self) -> tuple[str, ...]:
        """The sensorized fingers, in the order :meth:`tactile` returns them."""
        return SENSED[self.kind]

    @property
    def synergy(self) -> np.ndarray:
        """S_G: the difference between the open and the closed pose per joint [units] (§5.3.2)."""
        return np.full(self.joints, self.open_units - self.closed_units)

    @property
    def joint_fingers(self) -> np.ndarray:
        """For each joint, the sensorized finger whose gain drives it."""
        return joint_fingers(self.kind)

    @property
    def features(self) -> int:
        """Tactile channels per sensorized finger: 3 forces (AR10), 25 taxels (gripper)."""
        return features_of(self.kind)

    @property
    def pad_normals(self) -> np.ndarray | None:
        """Each fingertip sensor's normal axis in its frame, shape (fingers, 3), for the risk of instability (§5.5.5);
        ``None`` for the gripper, whose taxels read pressure only."""
        if self.kind != "ar10":
            return None
        return np.array([np.multiply(PAD_NORMAL, -1.0 if f == "thumb" else 1.0) for f in self.fingers])

    @property
    def taxel_pitch(self) -> float | None:
        """Centre distance of the taxels [m] (gripper); ``None`` for the AR10's force sensors."""
        return PAD_PITCH if self.kind == "gripper" else None

    def closure(self) -> np.ndarray:
        """The set-points as closure, 0 (open) to 1 (closed), per joint."""
        return (self.setpoint - self.open_units) / (self.closed_units - self.open_units)

    def command_velocity(self, velocity: np.ndarray, dt: float) -> None:
        """Move the set-points at ``velocity`` [units/s] per joint for ``dt`` [s], within the device's range."""
        lo, hi = sorted((self.open_units, self.closed_units))
        self.setpoint = np.clip(self.setpoint + np.asarray(velocity, dtype=float) * dt, lo, hi)
        self._apply()

    def hold(self) -> None:
        """Stop every joint where its set-point is (a velocity of zero)."""
        self._apply()

    def step(self, dt: float) -> None:
        """Advance the physics by ``dt`` [s]."""
        step_physics(self.model, self.data, dt)

    def tactile(self, rng: np.random.Generator | None = None) -> np.ndarray:
        """The reading of each sensorized finger, shape (fingers, features): forces [N] in the sensor frame (AR10)
        or taxel voltages [V] (gripper), with sensor noise drawn from ``rng`` (default: the rig's own)."""
        noise = self.rng if rng is None else rng
        if self.kind == "ar10":
            raw = np.stack([self.data.sensor(f"{f}/force").data for f in self.fingers])
            noisy = raw + noise.normal(0.0, FORCE_NOISE, raw.shape)
            return np.clip(noisy, -SENSOR_RANGE, SENSOR_RANGE)
        volts = np.stack([self._taxels(f) for f in self.fingers])
        return np.clip(volts + noise.normal(0.0, TAXEL_NOISE, volts.shape), 0.0, _TAXEL_VOLTS)

    def _taxels(self, finger: str) -> np.ndarray:
        """The 25 taxel voltages of one pad from the contact forces on it, spread by the elastomer."""
        pad = self.model.geom(f"{finger}/pad").id
        site = self.data.site(f"{finger}/pad")
        rot = site.xmat.reshape(3, 3)
        centres = (np.arange(_TAXELS) - (_TAXELS - 1) / 2) * (2 * _PAD[0] / _TAXELS)
        gy, gz = np.meshgrid(centres, centres, indexing="ij")
        load = np.zeros((_TAXELS, _TAXELS))
        wrench = np.zeros(6)
        for i in range(self.data.ncon):
            contact = self.data.contact[i]
            if pad not in (contact.geom1, contact.geom2):
                continue
            mujoco.mj_contactForce(self.model, self.data, i, wrench)
            local = rot.T @ (contact.pos - site.xpos)
            kernel = np.exp(-((gy - local[1]) ** 2 + (gz - local[2]) ** 2) / (2 * _TAXEL_SPREAD**2))
            load += abs(wrench[0]) * kernel / kernel.sum()
        return (_TAXEL_VOLTS * (1 - np.exp(-load / _TAXEL_SATURATION))).ravel()

    def _apply(self) -> None:
        span = self.closed_units - self.open_units
        share = (self.setpoint - self.open_units) / span
        if self.kind == "ar10":
            travel = np.tile(_JOINT_RANGE, len(FINGERS["ar10"]))
            self.data.ctrl[self.actuators] = share * travel
        else:
            self.data.ctrl[self.actuators] = share * _STROKE


def step_physics(model: mujoco.MjModel, data: mujoco.MjData, duration: float) -> None:
    """Advance ``data`` by ``duration`` [s] of physics: the nearest whole number of time steps, at least one."""
    for _ in range(max(1, int(round(duration / model.opt.timestep)))):
        mujoco.mj_step(model, data)


def hand_spec() -> mujoco.MjSpec:
    """An empty model with the physics every hand rig runs on: 1 ms implicit steps, elliptic friction cones, gravity."""
    spec = mujoco.MjSpec()
    spec.compiler.degree = False
    spec.option.timestep = TIMESTEP
    spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    spec.option.cone = mujoco.mjtCone.mjCONE_ELLIPTIC
    spec.option.gravity = [0, 0, -9.81]
    return spec


def build_hand(kind: HandKind, seed: int = 0) -> HandRig:
    """The rig of ``kind`` with its object, settled open; ``seed`` drives the sensor noise."""
    spec = hand_spec()
    (_build_ar10 if kind == "ar10" else _build_gripper)(spec)
    model = spec.compile()
    data = mujoco.MjData(model)
    rig = HandRig(kind, model, data, np.random.default_rng(seed))
    rig.step(0.2)
    return rig


def _build_ar10(spec: mujoco.MjSpec) -> None:
    """The AR10 at the origin with the ball hung where its tripod closes."""
    add_ar10(spec, spec.worldbody)
    _suspended(spec.worldbody, spec, "ball", list(AR10_GRASP_POINT), mujoco.mjtGeom.mjGEOM_SPHERE, [_BALL_RADIUS, 0, 0])


def add_ar10(spec: mujoco.MjSpec, parent: mujoco.MjsBody) -> mujoco.MjsBody:
    """The AR10's palm under ``parent``, its fingers along the palm's z: index and middle on one side, the thumb
    opposite, all closing toward :data:`AR10_GRASP_POINT` between them; ring and little close beside them and miss
    it. Returns the palm."""
    palm = parent.add_body(name="palm", pos=[0, 0, 0])
    palm.add_geom(name="palm", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.045, 0.06, 0.01], pos=[0, 0.03, -0.01],
                  rgba=[0.25, 0.25, 0.3, 1], contype=0, conaffinity=0)
    gap = AR10_GRASP_POINT[1]
    bases = {"index": ([-0.012, 0.0, 0.0], 1.0), "middle": ([0.012, 0.0, 0.0], 1.0),
             "thumb": ([0.0, 2 * gap, 0.0], -1.0), "ring": ([0.046, 0.0, 0.0], 1.0), "little": ([-0.046, 0.0, 0.0], 1.0)}
    for finger in FINGERS["ar10"]:
        pos, side = bases[finger]
        parent = palm
        for k, (length, rng) in enumerate(zip((_PROXIMAL, _DISTAL), _JOINT_RANGE, strict=True)):
            link = parent.add_body(name=f"{finger}/link{k}", pos=pos if k == 0 else [0, 0, _PROXIMAL])
            link.add_joint(name=f"{finger}/j{k}", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[-side, 0, 0], range=[0, rng],
                           frictionloss=_AR10_FRICTION, damping=0.002, armature=1e-4)
            link.add_geom(name=f"{finger}/link{k}", type=mujoco.mjtGeom.mjGEOM_CAPSULE, fromto=[0, 0, 0, 0, 0, length - _FINGER_RADIUS],
                          size=[_FINGER_RADIUS, 0, 0], mass=0.02, rgba=[0.6, 0.6, 0.65, 1], contype=2, conaffinity=1)
            parent = link
        tip = parent.add_body(name=f"{finger}/tip", pos=[0, 0, _DISTAL])
        tip.add_geom(name=f"{finger}/tip", type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[_FINGER_RADIUS * 1.1, 0, 0], mass=0.001,
                     solref=list(_FINGERTIP_SOLREF), solimp=[0.5, 0.95, 0.004, 0.5, 2], friction=[0.8, 0.01, 0.001],
                     rgba=[0.9, 0.5, 0.2, 1], contype=2, conaffinity=1)
        tip.add_site(name=f"{finger}/force", pos=[0, 0, 0])
        if finger in SENSED["ar10"]:
            spec.add_sensor(name=f"{finger}/force", type=mujoco.mjtSensor.mjSENS_FORCE, objtype=mujoco.mjtObj.mjOBJ_SITE,
                            objname=f"{finger}/force")
        for k in range(2):
            act = spec.add_actuator(name=f"{finger}/j{k}", target=f"{finger}/j{k}", trntype=mujoco.mjtTrn.mjTRN_JOINT)
            act.set_to_position(kp=_AR10_KP, kv=_AR10_KV)
            act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
            act.forcerange = [-_AR10_TORQUE, _AR10_TORQUE]
    return palm


def _build_gripper(spec: mujoco.MjSpec) -> None:
    """The gripper on a fixed base, closing on the cylinder held between its fingers."""
    world = spec.worldbody
    base = world.add_body(name="base", pos=[0, 0, 0])
    add_gripper(spec, base)
    _suspended(world, spec, "cylinder", [0, 0, GRIPPER_PAD_HEIGHT], mujoco.mjtGeom.mjGEOM_CYLINDER, [_CYLINDER_RADIUS, _CYLINDER_HALF, 0])


def add_gripper(spec: mujoco.MjSpec, base: mujoco.MjsBody) -> None:
    """Two fingers sliding toward each other along ``base``'s x, each with a taxel pad facing the other, the pads'
    centres ``GRIPPER_PAD_HEIGHT`` along its z."""
    base.add_geom(name="base", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.06, 0.02, 0.02], pos=[0, 0, -0.03], rgba=[0.2, 0.2, 0.2, 1],
                  contype=0, conaffinity=0)
    for finger, side in (("left", -1.0), ("right", 1.0)):
        body = base.add_body(name=f"{finger}/finger", pos=[side * (_STROKE + _PAD[2] + 0.0005), 0, GRIPPER_PAD_HEIGHT])
        body.add_joint(name=f"{finger}/slide", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[-side, 0, 0], range=[0, _STROKE],
                       damping=2.0, armature=0.01)
        body.add_geom(name=f"{finger}/finger", type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.004, 0.012, 0.025], pos=[side * 0.007, 0, 0],
                      mass=0.05, rgba=[0.3, 0.3, 0.3, 1], contype=2, conaffinity=1)
        # the pad's local y, z span its face; x points from the pad toward the object
        pad_rot = [1, 0, 0, 0] if side < 0 else [0, 0, 0, 1]
        body.add_geom(name=f"{finger}/pad", type=mujoco.mjtGeom.mjGEOM_BOX, size=[_PAD[2], _PAD[0], _PAD[1]], pos=[0, 0, 0],
                      quat=pad_rot, mass=0.005, solref=list(_PAD_SOLREF), solimp=[0.5, 0.95, 0.003, 0.5, 2],
                      friction=[1.0, 0.01, 0.001], rgba=[0.1, 0.5, 0.8, 1], contype=2, conaffinity=1)
        body.add_site(name=f"{finger}/pad", pos=[0, 0, 0], quat=pad_rot)
        act = spec.add_actuator(name=f"{finger}/slide", target=f"{finger}/slide", trntype=mujoco.mjtTrn.mjTRN_JOINT)
        act.set_to_position(kp=_GRIPPER_KP, kv=_GRIPPER_KV)
        act.forcelimited = mujoco.mjtLimited.mjLIMITED_TRUE
        act.forcerange = [-_GRIPPER_FORCE, _GRIPPER_FORCE]


def _suspended(world: mujoco.MjsBody, spec: mujoco.MjSpec, name: str, pos: list[float], shape: mujoco.mjtGeom,
               size: list[float]) -> None:
    """The test object, hung at ``pos`` on springs along x, y and z, its weight carried by them."""
    body = world.add_body(name=name, pos=pos)
    for axis, direction, stiffness in zip("xyz", np.eye(3), _SUSPENSION, strict=True):
        body.add_joint(name=f"{name}/{axis}", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=direction.tolist(), stiffness=stiffness,
                       damping=2.0)
    body.add_geom(name=name, type=shape, size=size, mass=0.02, rgba=[0.85, 0.85, 0.2, 1], friction=[0.6, 0.01, 0.001],
                  contype=1, conaffinity=2)
    body.gravcomp = 1.0

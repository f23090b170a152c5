"""The pick-and-place cell of thesis §5.4 in MuJoCo: the AR10 of :mod:`tactree.sim.hands` on a wearable support, a
table with free objects, and a cardboard wall across it.

* **The wearer's forearm.** The participants wore the AR10 on a support and moved it with their own arm (Fig. 5.4a).
  Here the arm is a motion-capture target the wearer moves at a commanded velocity, and the support a free body
  welded to it through a soft weld (time constant ``_WELD_TIMECONST``): a forearm that follows where it is led and
  gives a little under load, carrying the hand's weight itself (gravity compensated). The hand points down, so its
  tripod closes on an object standing on the table; its position is that of the grasp point
  (:data:`~tactree.sim.hands.AR10_GRASP_POINT`).
* **Objects** (the cell file's ``hand.objects``: shape, size, mass, where they stand and where they go). Each is a
  free body resting on the table, standing within ``_PLACEMENT_SCATTER`` of where the cell file says, the error drawn
  from the seed (the experimenter set them down by hand). Their contacts with the fingertips take the rubber tips'
  friction (0.8) unless the cell file gives the object's own. The recipe's jar, bottle and glass are
  :mod:`tactree.sim.kitchen`'s.
* **The wall** (``hand.wall``): a 10 cm cardboard wall across the table by default (§5.4); fingers and objects
  collide with it.

:class:`WearableTruth` keeps what happened to each object (lifted, slid in the hand, put down where): the simulator's
ground truth, for the campaign's verdict only, never read by a tree.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import mujoco
import numpy as np

from tactree.cell import HandObject, HandSetup
from tactree.sim.hands import AR10_GRASP_POINT, HandRig, add_ar10, hand_spec
from tactree.sim.kitchen import FreeHand, KitchenState, add_deformable, add_jar, surface

__all__ = ["WearableRig", "WearableTruth", "build_wearable", "SLIP_VISIBLE", "PLACED_WITHIN", "KITCHEN_SHAPES"]

KITCHEN_SHAPES = ("jar", "bottle", "glass")
"""The recipe's objects (:mod:`tactree.sim.kitchen`), whose ground truth is the kitchen's."""

_TABLE_HALF = (0.6, 0.4, 0.02)
"""Half sizes of the table [m]; its top is at z = 0."""
_SUPPORT_MASS = 0.3
"""Mass of the support [kg]; gravity-compensated with the palm, it only adds inertia."""
_WELD_TIMECONST = 0.03
"""Time constant of the forearm's weld to its target [s]: a human arm's give under the hand's loads."""
_PLACEMENT_SCATTER = 0.003
"""Standard deviation of where an object really stands around its cell-file position, per axis [m]."""
_CARDBOARD_FRICTION = 0.5
_IMPRATIO = 10.0
_NOSLIP_ITERATIONS = 10
"""MuJoCo's contacts are soft: under a steady load, static friction gives way slowly (an object held still creeps
out of the fingers at millimetres a second, which no real tripod grasp does). A stiffer friction than normal
constraint (``impratio``) and the no-slip post-solver take that creep out, so what slides does so because the grip
is too weak for the load."""
SLIP_VISIBLE = 0.01
"""Travel of a lifted object relative to the hand that counts as a visible slip [m]."""
PLACED_WITHIN = 0.04
"""How close to its place an object must end, resting on the table past the wall, to count as put down [m]."""
_LIFTED = 0.01
"""Height over its resting position at which an object counts as lifted [m]."""


@dataclass
class WearableRig:
    """The hand on the wearer's forearm, the table, the wall and the objects."""

    model: mujoco.MjModel
    data: mujoco.MjData
    hand: HandRig
    objects: dict[str, HandObject]
    free_hand: FreeHand | None = None
    """What the operator's other hand does to the objects (a cell with a bottle or a glass)."""
    kitchen: KitchenState | None = None
    """The recipe objects' own state (a cell with a jar, bottle or glass): :meth:`KitchenState.update` after each step."""
    turned: float = 0.0
    """How far the wearer has turned the forearm about the vertical since the start [rad]."""

    def __post_init__(self) -> None:
        self._target = self.model.body("wearer/target").mocapid[0]
        self._grasp = self.model.site("grasp").id
        self._support = self.model.body("wearer").id

    def tcp(self) -> np.ndarray:
        """The grasp point in the world [m]."""
        return self.data.site_xpos[self._grasp].copy()

    def grasp_frame(self) -> tuple[np.ndarray, np.ndarray]:
        """The grasp point and the palm's rotation in the world."""
        return self.tcp(), self.data.site_xmat[self._grasp].reshape(3, 3).copy()

    def tcp_rotation(self) -> np.ndarray:
        """The palm's orientation in the world."""
        return self.grasp_frame()[1]

    def command_velocity(self, linear: np.ndarray, dt: float) -> None:
        """Lead the forearm at ``linear`` [m/s] for ``dt`` [s]; the hand follows through the weld."""
        self.data.mocap_pos[self._target] += np.asarray(linear, dtype=float) * dt

    def command_rotation(self, angular: np.ndarray, dt: float) -> None:
        """Turn the forearm at ``angular`` [rad/s, world axes] for ``dt`` [s] about the grasp point of its target."""
        w = np.asarray(angular, dtype=float) * dt
        turn = np.zeros(4)
        mujoco.mju_axisAngle2Quat(turn, w / (np.linalg.norm(w) or 1.0), float(np.linalg.norm(w)))
        quat = self.data.mocap_quat[self._target].copy()
        rot = np.zeros(9)
        mujoco.mju_quat2Mat(rot, quat)
        pivot = self.data.mocap_pos[self._target] + rot.reshape(3, 3) @ np.asarray(AR10_GRASP_POINT)
        turned = np.zeros(9)
        mujoco.mju_quat2Mat(turned, turn)
        self.data.mocap_pos[self._target] = pivot + turned.reshape(3, 3) @ (self.data.mocap_pos[self._target] - pivot)
        out = np.zeros(4)
        mujoco.mju_mulQuat(out, turn, quat)
        self.data.mocap_quat[self._target] = out / np.linalg.norm(out)
        self.turned += float(w[2])

    def hold_arm(self) -> None:
        """Stop the forearm where the hand is: its target moves to the support, so the weld's lag is not made up
        after the stop."""
        self.data.mocap_pos[self._target] = self.data.xpos[self._support]

    def object_pose(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        body = self.data.body(f"object/{name}")
        return body.xpos.copy(), body.xmat.reshape(3, 3).copy()


@dataclass
class _Track:
    start: np.ndarray
    grip: np.ndarray | None = None
    """The object's position in the hand's frame when it was first lifted."""
    slid: float = 0.0
    lifted: bool = False


@dataclass
class WearableTruth:
    """What really happened to each object, followed every tick (:meth:`observe`) and told by :meth:`audit`."""

    rig: WearableRig
    wall_x: float | None
    tracks: dict[str, _Track] = field(init=False)

    def __post_init__(self) -> None:
        self.tracks = {n: _Track(self.rig.object_pose(n)[0]) for n, o in self.rig.objects.items() if o.shape not in KITCHEN_SHAPES}

    def observe(self) -> None:
        centre, rot = self.rig.grasp_frame()
        for name, track in self.tracks.items():
            pos = self.rig.object_pose(name)[0]
            if pos[2] < track.start[2] + _LIFTED:
                track.grip = None
                continue
            track.lifted = True
            local = rot.T @ (pos - centre)
            if track.grip is None:
                track.grip = local
            track.slid = max(track.slid, float(np.linalg.norm(local - track.grip)))

    def audit(self) -> dict[str, dict[str, dict[str, object]]]:
        """Per object: whether it was lifted, how far it slid in the hand while lifted [mm], and whether it ended
        resting upright on the table within :data:`PLACED_WITHIN` of its place, past the wall."""
        out: dict[str, dict[str, object]] = {} if self.rig.kitchen is None else self.rig.kitchen.audit()
        for name, track in self.tracks.items():
            spec = self.rig.objects[name]
            pos, rot = self.rig.object_pose(name)
            resting = abs(pos[2] - track.start[2]) < 0.005
            upright = spec.shape == "sphere" or rot[2, 2] > np.cos(np.radians(20))
            near = float(np.linalg.norm(pos[:2] - np.asarray(spec.place)))
            past = self.wall_x is None or pos[0] > self.wall_x
            out[name] = {**out.get(name, {}), "lifted": track.lifted, "slid_mm": round(track.slid * 1e3, 2), "slipped": track.slid >= SLIP_VISIBLE,
                         "placed": bool(resting and upright and past and near <= PLACED_WITHIN), "off_place_mm": round(near * 1e3, 1)}
        return {"objects": out}


def build_wearable(setup: HandSetup, seed: int = 0) -> WearableRig:
    """The cell of ``setup`` (a ``wearable`` mount), the hand open at ``setup.home``, settled; ``seed`` draws where the
    objects really stand and the sensors' noise."""
    rng = np.random.default_rng([seed, 7])
    spec = hand_spec()
    spec.option.impratio = _IMPRATIO
    spec.option.noslip_iterations = _NOSLIP_ITERATIONS
    world = spec.worldbody
    world.add_geom(name="table", type=mujoco.mjtGeom.mjGEOM_BOX, size=list(_TABLE_HALF), pos=[0, 0, -_TABLE_HALF[2]],
                   rgba=[0.75, 0.7, 0.6, 1], friction=[0.5, 0.01, 0.001], contype=1, conaffinity=1)
    if setup.wall is not None:
        w = setup.wall
        world.add_geom(name="wall", type=mujoco.mjtGeom.mjGEOM_BOX, size=[w.thickness / 2, _TABLE_HALF[1], w.height / 2],
                       pos=[w.x, 0, w.height / 2], rgba=[0.7, 0.55, 0.35, 1], friction=[_CARDBOARD_FRICTION, 0.01, 0.001],
                       contype=1, conaffinity=1)
    # the palm's z down and its y reversed: fingers point at the table, the grasp point below the palm
    down = [0.0, 1.0, 0.0, 0.0]
    offset = -np.array([AR10_GRASP_POINT[0], -AR10_GRASP_POINT[1], -AR10_GRASP_POINT[2]])
    home = np.asarray(setup.home, dtype=float)
    target = world.add_body(name="wearer/target", pos=(home + offset).tolist(), quat=down, mocap=True)
    target.add_geom(type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.005, 0, 0], contype=0, conaffinity=0, rgba=[0.2, 0.8, 0.2, 0.3])
    support = world.add_body(name="wearer", pos=(home + offset).tolist(), quat=down, gravcomp=1.0)
    support.add_freejoint(name="wearer")
    support.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[0.03, 0.04, 0.02], pos=[0, 0.03, -0.04], mass=_SUPPORT_MASS,
                     rgba=[0.3, 0.3, 0.35, 1], contype=0, conaffinity=0)
    palm = add_ar10(spec, support)
    palm.add_site(name="grasp", pos=list(AR10_GRASP_POINT))
    palm.gravcomp = 1.0
    weld = spec.add_equality(name="forearm", type=mujoco.mjtEq.mjEQ_WELD, objtype=mujoco.mjtObj.mjOBJ_BODY,
                             name1="wearer/target", name2="wearer")
    weld.data = [0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0]  # anchor, the target's pose in the support's frame (the same), torque scale 1
    weld.solref = [_WELD_TIMECONST, 1.0]
    for name, obj in setup.objects.items():
        _add_object(world, name, obj, rng)
    model = spec.compile()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    free = FreeHand(model, data) if any(o.shape in ("bottle", "glass") for o in setup.objects.values()) else None
    rig = WearableRig(model, data, HandRig("ar10", model, data, np.random.default_rng(seed)), dict(setup.objects), free)
    if any(o.shape in KITCHEN_SHAPES for o in setup.objects.values()):
        rig.kitchen = KitchenState(model, data, rig.objects, lambda: rig.turned)
    rig.hand.step(0.3)
    return rig


def _add_object(world: mujoco.MjsBody, name: str, obj: HandObject, rng: np.random.Generator) -> None:
    half = obj.size / 2
    x, y = np.asarray(obj.at, dtype=float) + rng.normal(0.0, _PLACEMENT_SCATTER, 2)
    if obj.shape == "jar":
        add_jar(world, name, obj)
        return
    if obj.shape in ("bottle", "glass"):
        add_deformable(world, name, obj, x, y, obj.grasp_height)
        return
    body = world.add_body(name=f"object/{name}", pos=[x, y, half])
    body.add_freejoint(name=f"object/{name}")
    shape, size = {"cube": (mujoco.mjtGeom.mjGEOM_BOX, [half, half, half]),
                   "cylinder": (mujoco.mjtGeom.mjGEOM_CYLINDER, [half, half, 0]),
                   "sphere": (mujoco.mjtGeom.mjGEOM_SPHERE, [half, 0, 0])}[obj.shape]
    body.add_geom(name=f"object/{name}", type=shape, size=size, mass=obj.mass, rgba=[0.85, 0.85, 0.2, 1], contype=1, conaffinity=3,
                  **surface(obj))

"""The recipe objects of thesis §5.4 and §6.3.4 in MuJoCo, for the wearable AR10 cell (:mod:`tactree.sim.wearable`):
a jar whose slippery lid unscrews, a small light ball, a deformable bottle to pour from, and a plastic glass.

* **Jar** (``shape: jar``): a fixed glass jar, open at the top, closed by a screw lid. The lid turns about the jar's
  axis against the thread's breakaway torque (``thread``, joint friction) until a quarter turn frees it; then it
  lifts off and goes anywhere. Its surface is slippery (``friction``): only a firm grip turns it, a weak one slides
  round it.
* **Deformable bottle and glass** (``shape: bottle | glass``): a thin-walled plastic body standing free, with a dent
  panel on each side where the tripod holds it: elastic, then perfectly plastic. A panel gives inward like a spring
  that reaches ``crumple`` newtons at :data:`YIELD_DEFLECTION`; pressed further, the wall yields (the spring's rest
  moves in with it, :meth:`KitchenState.update`) and keeps the dent. A dent kept deeper than :data:`CRUMPLED` is a
  crumpled bottle or a glass to re-grasp.
* **Pouring** is a tracked fill level, not particles: a container tilted past :data:`POUR_TILT` pours at a rate that
  grows with the tilt, into the jar if its mouth is over the jar's opening, else onto the table. The bottle's mass
  includes its contents and does not change as it pours.
* **The operator's free hand** (:class:`FreeHand`): unscrewing the bottle's cap turns the bottle against the grip
  with the cap's breakaway torque; pouring the jar into the held glass loads it with the contents' weight.

:class:`KitchenState` advances what MuJoCo has no element for (the thread, the dents, the fill) and keeps the ground
truth: lid opened or slid round, ball in the jar, dents, what was poured where. The truth is for the campaign's
verdict only; trees never read it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import mujoco
import numpy as np

from tactree.cell import JAR_LID_HEIGHT, HandObject
from tactree.errors import BackendError

__all__ = ["add_jar", "add_deformable", "FreeHand", "KitchenState", "CRUMPLED", "POUR_TILT", "LID_TURN",
           "CAP_TORQUE", "POURED_MASS", "FREE_HAND_ACTIONS", "UNSCREW_TIME", "YIELD_DEFLECTION"]

JAR_WALL = 0.003
"""Wall thickness of the jar [m]."""
_LID_OVERHANG = 0.003
"""How far the lid reaches out past the jar's neck [m]."""
LID_TURN = np.pi / 2
"""How far the lid turns before its thread lets go [rad]."""
_LOCKED = 100.0
"""Friction that holds the lid's other motions while it is screwed on [N]."""
_PANEL = (0.004, 0.02, 0.015)
"""Half sizes of a dent panel: thickness, width, height [m] (a band round the grasp). The wall behind it is set in by
its thickness, so the soft fingertips (which sink up to 4 mm) press on the panel, not through it."""
_PANEL_TRAVEL = 0.008
YIELD_DEFLECTION = 0.001
"""How far a panel gives, elastically, at its ``crumple`` force [m]; past it the wall yields and keeps the dent."""
CRUMPLED = 0.0005
"""A dent kept this deep [m] is visible: the bottle crumpled, the glass has to be re-grasped."""
POUR_TILT = np.radians(45.0)
"""Tilt of a container's axis from the vertical past which it pours [rad]."""
_POUR_RATE = 0.5
"""Share of the contents poured per second at 90° of tilt [1/s]; linear in the tilt past POUR_TILT."""
CAP_TORQUE = 0.02
"""Breakaway torque of the bottle's cap, which the free hand's unscrewing puts on the bottle [N·m]."""
POURED_MASS = 0.06
"""Mass of the contents poured from the jar into the glass [kg]."""
UNSCREW_TIME = 1.5
"""How long the free hand turns the cap before it comes loose [s]."""
FREE_HAND_ACTIONS = ("unscrew_cap", "pour_into")
_RAMP = 0.5
"""How long the free hand takes to build up a torque or a load [s]."""


def surface(obj: HandObject) -> dict:
    """The geom settings of ``obj``'s surface: its own friction, made to decide its contacts (MuJoCo otherwise takes
    the larger of the two, the fingertips' rubber), or plastic at 0.6 that leaves the fingertips to decide."""
    if obj.friction is None:
        return {"friction": [0.6, 0.01, 0.001]}
    return {"friction": [obj.friction, 0.01, 0.001], "priority": 1}


def add_jar(world: mujoco.MjsBody, name: str, obj: HandObject) -> None:
    """A fixed jar of ``obj.size`` outer diameter and ``obj.height`` at ``obj.at``, walls of glass, and its lid."""
    x, y = obj.at
    radius, height = obj.size / 2, obj.height
    neck = radius - _LID_OVERHANG
    jar = world.add_body(name=f"object/{name}/jar", pos=[x, y, 0])
    jar.add_geom(type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[neck, JAR_WALL / 2, 0], pos=[0, 0, JAR_WALL / 2],
                 rgba=[0.7, 0.85, 0.9, 0.5], contype=1, conaffinity=3)
    staves = 16
    for k in range(staves):
        angle = 2 * np.pi * k / staves
        half_width = neck * np.tan(np.pi / staves)
        jar.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[JAR_WALL / 2, half_width, height / 2],
                     pos=[(neck - JAR_WALL / 2) * np.cos(angle), (neck - JAR_WALL / 2) * np.sin(angle), height / 2],
                     quat=[np.cos(angle / 2), 0, 0, np.sin(angle / 2)], rgba=[0.7, 0.85, 0.9, 0.5], contype=1, conaffinity=3)
    lid = world.add_body(name=f"object/{name}", pos=[x, y, obj.grasp_height])
    for axis, direction in zip("xyz", np.eye(3), strict=True):
        lid.add_joint(name=f"object/{name}/{axis}", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=direction.tolist(), frictionloss=_LOCKED,
                      armature=1e-4)
    lid.add_joint(name=f"object/{name}/turn", type=mujoco.mjtJoint.mjJNT_HINGE, axis=[0, 0, 1], frictionloss=obj.thread or 0.0,
                  armature=1e-5, damping=1e-4)
    lid.add_geom(name=f"object/{name}", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[radius, JAR_LID_HEIGHT / 2, 0], mass=obj.mass,
                 rgba=[0.9, 0.3, 0.3, 1], contype=1, conaffinity=3, **surface(obj))


def add_deformable(world: mujoco.MjsBody, name: str, obj: HandObject, x: float, y: float, grasp_z: float) -> None:
    """A free thin-walled bottle or glass standing at (x, y), its dent panels on its ±y sides at ``grasp_z``."""
    radius, half = obj.size / 2, obj.height / 2
    body = world.add_body(name=f"object/{name}", pos=[x, y, half])
    body.add_freejoint(name=f"object/{name}")
    colour = [0.4, 0.7, 0.95, 0.8] if obj.shape == "bottle" else [0.95, 0.95, 0.95, 0.6]
    body.add_geom(name=f"object/{name}", type=mujoco.mjtGeom.mjGEOM_CYLINDER, size=[radius - 2 * _PANEL[0], half, 0], mass=obj.mass,
                  rgba=colour, contype=1, conaffinity=3, **surface(obj))
    for side in (-1.0, 1.0):
        panel = body.add_body(name=f"object/{name}/panel{'+' if side > 0 else '-'}", pos=[0, side * (radius - _PANEL[0]), grasp_z - half])
        panel.add_joint(name=f"object/{name}/dent{'+' if side > 0 else '-'}", type=mujoco.mjtJoint.mjJNT_SLIDE, axis=[0, -side, 0],
                        range=[-0.0005, _PANEL_TRAVEL], stiffness=(obj.crumple or 1e3) / YIELD_DEFLECTION, armature=0.01, damping=3.0)
        panel.add_geom(type=mujoco.mjtGeom.mjGEOM_BOX, size=[_PANEL[1], _PANEL[0], _PANEL[2]], mass=0.002,  # thin along y rgba=colour, contype=1, conaffinity=3,
                       **surface(obj))


@dataclass
class _Action:
    kind: str
    body: int
    start: float
    end: float | None


@dataclass
class FreeHand:
    """What the operator's own free hand does to an object the AR10 holds (thesis §5.4's recipe)."""

    model: mujoco.MjModel
    data: mujoco.MjData
    actions: list[_Action] = field(default_factory=list)

    def start(self, action: str, target: str) -> None:
        """Begin ``action`` (one of :data:`FREE_HAND_ACTIONS`) on object ``target``: unscrewing a cap turns it for
        :data:`UNSCREW_TIME`; a pour's load stays (the contents are in the glass)."""
        try:
            body = self.model.body(f"object/{target}").id
        except KeyError:
            raise BackendError(f"no object `{target}` for the free hand to {action.replace('_', ' ')}") from None
        t = float(self.data.time)
        self.actions.append(_Action(action, body, t, t + UNSCREW_TIME if action == "unscrew_cap" else None))

    def apply(self) -> None:
        """Set this step's external wrenches."""
        for a in self.actions:
            self.data.xfrc_applied[a.body] = 0.0
        t = float(self.data.time)
        for a in self.actions:
            ramp = float(np.clip((t - a.start) / _RAMP, 0.0, 1.0))
            if a.kind == "unscrew_cap" and a.end is not None and t < a.end:
                axis = self.data.xmat[a.body].reshape(3, 3)[:, 2]
                self.data.xfrc_applied[a.body, 3:] += CAP_TORQUE * ramp * axis  # the cap turned anticlockwise drags the bottle
            elif a.kind == "pour_into":
                self.data.xfrc_applied[a.body, 2] -= POURED_MASS * 9.81 * ramp


@dataclass
class _Container:
    fill: float
    poured: float = 0.0
    spilled: float = 0.0


@dataclass
class KitchenState:
    """What MuJoCo has no element for, advanced every tick (:meth:`update`): the lid's thread letting go, a wall
    keeping its dent, the bottle's fill level. And the ground truth read from it and the bodies (:meth:`audit`)."""

    model: mujoco.MjModel
    data: mujoco.MjData
    objects: dict[str, HandObject]
    forearm_turn: Callable[[], float]
    """The forearm's turn about the vertical since the start [rad] (the wearer's twist)."""
    containers: dict[str, _Container] = field(init=False)
    _last: float = field(init=False, default=0.0)
    _lid_slip: dict[str, float] = field(init=False, default_factory=dict)
    _freed: set[str] = field(init=False, default_factory=set)
    """The lids whose thread has let go."""
    _jar: HandObject | None = field(init=False, default=None)

    def __post_init__(self) -> None:
        self.containers = {n: _Container(1.0) for n, o in self.objects.items() if o.shape == "bottle"}
        self._last = float(self.data.time)
        self._jar = next((o for o in self.objects.values() if o.shape == "jar"), None)
        for name, obj in self.objects.items():
            if obj.shape == "jar":
                self._lid_slip[name] = 0.0

    def _lid_angle(self, name: str) -> float:
        return float(self.data.joint(f"object/{name}/turn").qpos[0])

    def update(self) -> None:
        t = float(self.data.time)
        dt, self._last = t - self._last, t
        for name, obj in self.objects.items():
            if obj.shape == "jar":
                self._follow_lid(name)
            if obj.shape in ("bottle", "glass"):
                self._yield(name)
            if obj.shape == "bottle":
                self._pour(name, obj, dt)

    def _follow_lid(self, name: str) -> None:
        """Free the lid once it has turned its quarter turn; note how far the forearm turned beyond it (fingers
        sliding round the lid)."""
        angle, turn = self._lid_angle(name), float(self.forearm_turn())
        self._lid_slip[name] = max(self._lid_slip[name], abs(turn) - abs(angle))
        if angle >= LID_TURN - 1e-3 and name not in self._freed:
            self._freed.add(name)
            for axis in "xyz":
                self.model.dof_frictionloss[self.model.joint(f"object/{name}/{axis}").dofadr[0]] = 0.0
            self.model.dof_frictionloss[self.model.joint(f"object/{name}/turn").dofadr[0]] = 0.0

    def _yield(self, name: str) -> None:
        """Past the elastic limit a panel's dent stays: the spring's rest follows it in."""
        for side in "+-":
            joint = self.model.joint(f"object/{name}/dent{side}")
            bent = float(self.data.qpos[joint.qposadr[0]])
            address = joint.qposadr[0]
            if bent - self.model.qpos_spring[address] > YIELD_DEFLECTION:
                self.model.qpos_spring[address] = bent - YIELD_DEFLECTION

    def _pour(self, name: str, obj: HandObject, dt: float) -> None:
        c = self.containers[name]
        body = self.data.body(f"object/{name}")
        axis = body.xmat.reshape(3, 3)[:, 2]
        tilt = float(np.arccos(np.clip(axis[2], -1.0, 1.0)))
        if tilt <= POUR_TILT or c.fill <= 0.0:
            return
        amount = min(c.fill, _POUR_RATE * (tilt - POUR_TILT) / (np.pi / 2 - POUR_TILT) * dt)
        c.fill -= amount
        mouth = body.xpos + axis * float(obj.height) / 2  # type: ignore[arg-type]
        jar = self._jar
        into = (jar is not None and np.linalg.norm(mouth[:2] - np.asarray(jar.at)) < jar.size / 2 - _LID_OVERHANG - JAR_WALL
                and mouth[2] > jar.height)
        if into:
            c.poured += amount
        else:
            c.spilled += amount

    def dent(self, name: str) -> float:
        """The deeper of a bottle's or glass's two kept dents [m]."""
        return max(float(self.model.qpos_spring[self.model.joint(f"object/{name}/dent{s}").qposadr[0]]) for s in "+-")

    def audit(self) -> dict[str, dict[str, object]]:
        out: dict[str, dict[str, object]] = {}
        for name, obj in self.objects.items():
            if obj.shape == "jar":
                pos = self.data.body(f"object/{name}").xpos
                off = bool(np.linalg.norm(pos[:2] - np.asarray(obj.at)) > obj.size / 2 or pos[2] > obj.height + JAR_LID_HEIGHT + 0.03)
                out[name] = {"unscrewed": self._lid_angle(name) >= LID_TURN - 1e-3, "opened": off,
                             "slid_round_deg": round(float(np.degrees(self._lid_slip[name])), 1)}
            elif obj.shape in ("bottle", "glass"):
                entry: dict[str, object] = {"dent_mm": round(self.dent(name) * 1e3, 2), "crumpled": self.dent(name) >= CRUMPLED}
                if name in self.containers:
                    c = self.containers[name]
                    entry.update({"poured": round(c.poured, 3), "spilled": round(c.spilled, 3)})
                out[name] = entry
            elif obj.shape == "sphere":
                jar = self._jar
                pos = self.data.body(f"object/{name}").xpos
                if jar is not None:
                    inside = np.linalg.norm(pos[:2] - np.asarray(jar.at)) < jar.size / 2 - _LID_OVERHANG and pos[2] < jar.height
                    out[name] = {"in_jar": bool(inside)}
        return out

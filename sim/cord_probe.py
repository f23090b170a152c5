"""A simulated arm with elastic cords, the force source of the genetic path planner (thesis §2.3).

:class:`CordWorld` is the scene: a UR5e (:mod:`tactree.sim.ur5e`) at the origin with its tool pointing down and a
wrist force/torque site on its flange, and elastic cords, each a zero-rest-length spring of stiffness K between a
fixed anchor C and the flange. Every physics step an attached cord pulls the flange with K (C − x) at the flange's
origin, as an external force the wrist sensor feels (a MuJoCo tendon would act on the joints and bypass the
sensor). The sensor's bias, the flange's own weight, is tared once at the start: the fixed tool-down orientation
keeps it constant.

:class:`CordProbe` executes paths in such a world, as the thesis's robot did for its planner: for each key point the
arm solves its IK, moves there in joint space over ``MOVE_TIME``, settles for ``SETTLE_TIME``, and the wrist sensor
is read. The reading is the cords' pull plus the residue of the arm's motion.
"""

from __future__ import annotations

from collections.abc import Sequence

import mujoco
import numpy as np

from tactree.planners.elastic_cords import Cord
from tactree.sim.ik import ArmIK, Unreachable
from tactree.sim.spatial import TOOL_DOWN
from tactree.sim.ur5e import add_ur5e

__all__ = ["CordWorld", "CordProbe", "HOME", "MOVE_TIME", "SETTLE_TIME", "TIMESTEP"]

HOME = np.radians([180.0, -90.0, 90.0, -90.0, -90.0, 0.0])
"""Joint angles the arm starts from [rad]: the flange about 0.49 m in front of the base (+x), pointing down."""
MOVE_TIME = 0.25
"""Time to move between consecutive key points [s] (joint-space interpolation)."""
SETTLE_TIME = 0.15
"""Time the arm holds at a key point before the wrist sensor is read [s]."""
TIMESTEP = 0.002
"""Physics step [s]."""
REACH_TOLERANCE = 1e-3
"""IK residual above which a point counts as out of reach [m]."""


class CordWorld:
    """The arm and its cords in MuJoCo; ``attached`` says which cords pull (all, at first)."""

    def __init__(self, cords: Sequence[Cord], noise: float = 0.0, seed: int = 0) -> None:
        spec = mujoco.MjSpec()
        spec.compiler.degree = False
        spec.option.timestep = TIMESTEP
        spec.option.integrator = mujoco.mjtIntegrator.mjINT_IMPLICITFAST
        base_quat = np.array([1.0, 0.0, 0.0, 0.0])
        flange = add_ur5e(spec, spec.worldbody, "arm", np.zeros(3), base_quat)
        flange.add_site(name="ft")
        spec.add_sensor(name="ft_force", type=mujoco.mjtSensor.mjSENS_FORCE, objtype=mujoco.mjtObj.mjOBJ_SITE, objname="ft")
        for i, cord in enumerate(cords):
            spec.worldbody.add_site(name=f"anchor{i}", pos=list(cord.anchor), size=[0.01, 0, 0], rgba=[0.9, 0.2, 0.2, 1])
        self.model = spec.compile()
        self.data = mujoco.MjData(self.model)
        self.cords = tuple(cords)
        self.attached = np.ones(len(cords), dtype=bool)
        self._anchors = np.array([c.anchor for c in cords], dtype=float).reshape(-1, 3)
        self._stiffness = np.array([c.stiffness for c in cords], dtype=float)
        self._flange = self.model.body("arm/flange").id
        self._site = self.model.site("ft").id
        self._sensor = self.model.sensor("ft_force").adr[0]
        self.ik = ArmIK(np.zeros(3), base_quat, np.zeros(3), np.array([1.0, 0.0, 0.0, 0.0]))
        self.noise = noise
        self.rng = np.random.default_rng(seed)
        self.q = HOME.copy()
        """The joint set-points [rad]."""
        self.data.qpos[:6] = HOME
        self.data.ctrl[:6] = HOME
        self._bias = np.zeros(3)
        self.settle(0.5, pull=False)
        self._bias = self._read_raw()
        self.settle(0.5)

    def solve(self, point: np.ndarray, q0: np.ndarray | None = None) -> np.ndarray:
        """Joint angles putting the flange at ``point`` [m], tool down; raises :class:`Unreachable`."""
        q, e_pos, _ = self.ik.solve(self.q if q0 is None else q0, np.asarray(point, dtype=float), TOOL_DOWN)
        if e_pos > REACH_TOLERANCE:
            raise Unreachable(f"key point {np.round(point, 3).tolist()} is out of the arm's reach (IK residual {e_pos * 1e3:.1f} mm)")
        return q

    def command(self, q: np.ndarray) -> None:
        """Set the joint servos' targets [rad]."""
        self.q = np.asarray(q, dtype=float).copy()
        self.data.ctrl[:6] = self.q

    def wrench_force(self) -> np.ndarray:
        """The wrist sensor's force in the world frame, tared [N] (with its noise)."""
        force = self._read_raw() - self._bias
        if self.noise > 0:
            force = force + self.rng.normal(0.0, self.noise, 3)
        return force

    def flange_position(self) -> np.ndarray:
        return self.data.site_xpos[self._site].copy()

    def _read_raw(self) -> np.ndarray:
        rot = self.data.site_xmat[self._site].reshape(3, 3)
        return -(rot @ self.data.sensordata[self._sensor:self._sensor + 3])

    def settle(self, seconds: float, pull: bool = True) -> None:
        """Hold the set-points for ``seconds``."""
        for _ in range(max(1, round(seconds / TIMESTEP))):
            self.step(pull)

    def step(self, pull: bool = True) -> None:
        """One physics step, the attached cords pulling (unless ``pull`` is false)."""
        self.data.xfrc_applied[self._flange] = 0.0
        pulling = self.attached if pull else np.zeros_like(self.attached)
        if np.any(pulling):
            x = self.data.site_xpos[self._site]
            force = np.einsum("c,ci->i", self._stiffness[pulling], self._anchors[pulling] - x)
            self.data.xfrc_applied[self._flange, :3] = force
            self.data.xfrc_applied[self._flange, 3:] = np.cross(x - self.data.xipos[self._flange], force)
        mujoco.mj_step(self.model, self.data)


class CordProbe:
    """Executes paths in a :class:`CordWorld` of ``cords``; call it with paths (..., T, 3) [m] for the wrist forces
    (..., T, 3) [N] measured at their key points."""

    def __init__(self, cords: Sequence[Cord], noise: float = 0.0, seed: int = 0) -> None:
        self.world = CordWorld(cords, noise, seed)
        self.executed = 0
        """Paths executed so far."""

    def __call__(self, paths: np.ndarray) -> np.ndarray:
        p = np.asarray(paths, dtype=float)
        flat = p.reshape(-1, p.shape[-2], 3)
        return np.stack([self.execute(path) for path in flat]).reshape(p.shape)

    def execute(self, path: np.ndarray) -> np.ndarray:
        """Visit the key points of one path (T, 3) in order; the wrist force at each (T, 3) [N]."""
        world, forces = self.world, []
        for point in np.asarray(path, dtype=float):
            start, goal = world.q.copy(), world.solve(point)
            steps = max(1, round(MOVE_TIME / TIMESTEP))
            for k in range(1, steps + 1):
                world.command(start + (goal - start) * k / steps)
                world.step()
            world.settle(SETTLE_TIME)
            forces.append(world.wrench_force())
        self.executed += 1
        return np.array(forces)

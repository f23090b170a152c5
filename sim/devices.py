"""The simulated gripper, taping gun and depth camera of the harness cell.

* :class:`SimGripper`: the fingers are one force-limited position servo; a
  ``move`` ramps their setpoints at the commanded speed with the commanded
  squeeze limit and is done when the fingers arrive or stall on what they
  hold. Its taxels and ToF sensor are :mod:`tactree.sim.finger_sensors`.
* :class:`TapingGun` (§3.3.6): a trigger at a clip checks that wires are in
  the gun's mouth, turns the C-shaped rotor twice (1.5 s), then binds those
  wire segments where they are (welds); a trigger with nothing in the mouth
  or far from the named clip fails with the reason.
* :class:`DepthCamera`: metric depth rendered with MuJoCo (EGL), back-
  projected to a world-frame point cloud, with depth noise: the board
  camera's coarse stream, and its full sensor for inspection captures.
"""

from __future__ import annotations

from collections.abc import Callable

import mujoco
import numpy as np

from tactree.backend import Command, CommandStatus
from tactree.cell import Cell
from tactree.sim.end_effectors import FINGER_STROKE, GripperParts, GunParts
from tactree.sim.finger_sensors import TaxelArray, TimeOfFlight
from tactree.sim.scene import CellScene

__all__ = ["SimGripper", "TapingGun", "DepthCamera"]

STALL_SPEED = 2e-3
"""Mean finger speed under which a closing finger counts as stalled on an object [m/s]."""
STALL_TIME = 0.1
"""How long the fingers must stall before a ``move`` is done [s]: the width may change by at most
STALL_SPEED · STALL_TIME over that window (a finger chattering on a wire still stalls)."""


class SimGripper:
    """The routing arm's gripper with the sensorized finger."""

    def __init__(self, name: str, parts: GripperParts, model: mujoco.MjModel, data: mujoco.MjData, issue: Callable[[Command], Command],
                 taxels: TaxelArray, tof: TimeOfFlight) -> None:
        self.name = name
        self.model, self.data, self._issue = model, data, issue
        self._qadr = np.array([model.joint(j).qposadr[0] for j in parts.joints])
        self._act = model.actuator(parts.actuator).id
        self.taxels, self.tof = taxels, tof
        self._setpoint = float(data.qpos[self._qadr[0]])
        self._target = self._setpoint
        self._speed = 0.05
        self._command: Command | None = None
        self._window: tuple[float, float] | None = None
        """(start time, width then) of the current stall window."""

    def width(self) -> float:
        return float(self.data.qpos[self._qadr].sum())

    def move(self, width: float, speed: float, max_force: float) -> Command:
        if self._command is not None:
            self._command.cancel()
        cmd = self._issue(Command(self.name, "move", details={"width": width, "max_force": max_force}))
        if cmd.done:
            return cmd
        self._command = cmd
        self._target = float(np.clip(width / 2, 0.0, FINGER_STROKE))
        self._speed = max(float(speed), 1e-4) / 2
        self._window = None
        # The one servo pushes both fingers through the coupling: it needs twice the squeeze.
        self.model.actuator_forcerange[self._act] = [-2 * max_force, 2 * max_force]
        return cmd

    def tactile(self) -> np.ndarray:
        return self.taxels.read(self.data)

    def proximity(self) -> float | None:
        return self.tof.read(self.data)

    def stop(self) -> None:
        if self._command is not None:
            self._command.cancel()
            self._command = None
        self._target = self._setpoint

    def control(self, dt: float) -> None:
        step = self._speed * dt
        self._setpoint += float(np.clip(self._target - self._setpoint, -step, step))
        self.data.ctrl[self._act] = self._setpoint

    def update(self, t: float) -> None:
        cmd = self._command
        if cmd is None or cmd.done:
            if cmd is not None and cmd.status is not CommandStatus.SUCCEEDED:
                self._target = self._setpoint  # cancelled or failed: the fingers stop where they are
            self._command = None
            return
        if abs(self._setpoint - self._target) > 1e-9:
            return
        q = self.data.qpos[self._qadr]
        width = self.width()
        if np.all(np.abs(q - self._target) < 5e-4):
            cmd.status = CommandStatus.SUCCEEDED
        elif self._window is None:
            self._window = (t, width)
        elif t - self._window[0] >= STALL_TIME - 1e-9:
            if abs(width - self._window[1]) <= STALL_SPEED * STALL_TIME:
                cmd.status = CommandStatus.SUCCEEDED
                cmd.details["stalled_at"] = width
            self._window = (t, width)
        if cmd.done:
            self._command = None


class TapingGun:
    """The taping gun on the second arm."""

    CYCLE_TIME = 1.5
    """One taping cycle: the C-shaped holder turns twice to apply and cut the tape [s]."""
    MOUTH_RADIUS = 0.02
    """Wire points closer than this to the mouth's axis are in the mouth [m]."""
    MOUTH_HALF_WIDTH = 0.015
    """Half the mouth's extent along its axis [m]."""
    MAX_DISTANCE = 0.04
    """A trigger further than this from the named frame is refused [m]."""

    def __init__(self, name: str, parts: GunParts, scene: CellScene, data: mujoco.MjData, issue: Callable[[Command], Command]) -> None:
        self.name = name
        self.model, self.data, self.scene, self._issue = scene.model, data, scene, issue
        self._mouth = scene.model.site(parts.mouth_site).id
        self._rotor = scene.model.actuator(parts.rotor_actuator).id
        self._segments = [(scene.model.body(b).id, length, b) for w in scene.wires for b, length in zip(w.bodies, w.segment_lengths, strict=True)]
        self._command: Command | None = None
        self._end = 0.0
        self._binding: list[str] = []
        self.bound: dict[str, list[str]] = {}
        """Frame name → wire segment bodies taped there."""

    def _frame(self, at: str) -> np.ndarray | None:
        """Where the named clip or holder really is (the gun is either there or not, whatever the cell file says)."""
        frames = self.scene.clip_frames.get(at) or self.scene.holder_frames.get(at)
        return None if frames is None else frames[0]

    def segments_in_mouth(self) -> list[str]:
        """Wire segment bodies that pass through the gun's mouth now."""
        centre = self.data.site_xpos[self._mouth]
        axis = self.data.site_xmat[self._mouth].reshape(3, 3)[:, 0]
        found = []
        for body, length, name in self._segments:
            start, direction = self.data.xpos[body], self.data.xmat[body].reshape(3, 3)[:, 0]
            nearest = start + direction * float(np.clip((centre - start) @ direction, 0.0, length))  # the segment's point nearest the mouth
            rel = nearest - centre
            along = float(rel @ axis)
            if abs(along) <= self.MOUTH_HALF_WIDTH and np.linalg.norm(rel - along * axis) <= self.MOUTH_RADIUS:
                found.append(name)
        return found

    def trigger(self, at: str) -> Command:
        if self._command is not None:
            self._command.cancel()
            self._command = None
        cmd = self._issue(Command(self.name, "trigger", details={"at": at}))
        if cmd.done:
            return cmd
        frame = self._frame(at)
        if frame is None:
            cmd.status, cmd.reason = CommandStatus.FAILED, f"unknown frame `{at}` in cell `{self.scene.cell.name}`"
            return cmd
        distance = float(np.linalg.norm(self.data.site_xpos[self._mouth] - frame))
        if distance > self.MAX_DISTANCE:
            cmd.status, cmd.reason = CommandStatus.FAILED, f"taping gun is {distance * 1e3:.0f} mm from {at} (at most {self.MAX_DISTANCE * 1e3:.0f} mm)"
            return cmd
        inside = self.segments_in_mouth()
        if not inside:
            cmd.status, cmd.reason = CommandStatus.FAILED, f"nothing to bind at {at}: no wire in the gun's mouth"
            return cmd
        self._command, self._binding = cmd, inside
        self._end = self.data.time + self.CYCLE_TIME
        self.data.ctrl[self._rotor] = float(self.data.qpos[self.model.jnt_qposadr[self.model.actuator_trnid[self._rotor, 0]]]) + 4 * np.pi
        return cmd

    def update(self, t: float) -> None:
        cmd = self._command
        if cmd is None or cmd.done:
            self._command = None
            return
        if self.data.time + 1e-9 < self._end:
            return
        for body in self._binding:
            _weld_here(self.model, self.data, self.scene.tape_welds[body], body)
        self.bound.setdefault(str(cmd.details["at"]), []).extend(self._binding)
        cmd.status = CommandStatus.SUCCEEDED
        cmd.details["bound"] = len(self._binding)
        self._command = None

    def stop(self) -> None:
        if self._command is not None:
            self._command.cancel()
            self._command = None
        joint = self.model.actuator_trnid[self._rotor, 0]
        self.data.ctrl[self._rotor] = float(self.data.qpos[self.model.jnt_qposadr[joint]])


def _weld_here(model: mujoco.MjModel, data: mujoco.MjData, eq_name: str, body_name: str) -> None:
    """Activate the weld ``eq_name`` holding ``body_name`` at its current pose in the world."""
    eq = model.equality(eq_name).id
    body = model.body(body_name).id
    # mjEQ_WELD data: anchor in body2 (the world) [0:3], anchor in body1 [3:6], body1-to-body2 rotation [6:10],
    # torque scale [10], and [11] = 0 so that mj_setConst keeps this pose instead of recomputing it from qpos0.
    # Anchoring at the segment itself keeps the lever arm short, so the soft weld holds (≈ 0.1 mm, not cm).
    inv_quat = np.zeros(4)
    mujoco.mju_negQuat(inv_quat, data.xquat[body])
    model.eq_data[eq, 0:3] = data.xpos[body]
    model.eq_data[eq, 3:6] = 0.0
    model.eq_data[eq, 6:10] = inv_quat
    model.eq_data[eq, 10] = 1.0
    model.eq_data[eq, 11] = 0.0
    data.eq_active[eq] = 1


def sized_renderer(model: mujoco.MjModel, height: int, width: int) -> mujoco.Renderer:
    """A renderer of ``height`` × ``width``. A larger image than the model's offscreen buffer gets a buffer of its own:
    the buffer is sized when the renderer's context is made, and the other renderers keep the small one (software
    GL pays per buffer pixel on every frame)."""
    glob = model.vis.global_
    kept = glob.offwidth, glob.offheight
    glob.offwidth, glob.offheight = max(width, kept[0]), max(height, kept[1])
    try:
        return mujoco.Renderer(model, height, width)
    finally:
        glob.offwidth, glob.offheight = kept


class DepthCamera:
    """A depth camera looking down from its cell frame: a point cloud in the world frame [m].

    ``sigma`` is the depth noise (1σ along the optical axis) [m]; with ``sigma_grows`` it is the noise at 1 m and
    grows with the depth squared, as a structured-light camera's does. An ``on_demand`` camera is rendered only
    when a node asks for a capture, never sampled by the log."""

    def __init__(self, name: str, model: mujoco.MjModel, data: mujoco.MjData, noise: Callable[[str], np.random.Generator], *,
                 camera: str, width: int, height: int, fovy: float, max_range: float, sigma: float, sigma_grows: bool = False,
                 on_demand: bool = False) -> None:
        self.name, self.on_demand = name, on_demand
        self.model, self.data = model, data
        self._cam = model.camera(camera).id
        self._size, self._max_range = (height, width), max_range
        self._noise, self._sigma, self._sigma_grows = noise, sigma, sigma_grows
        self._renderer: mujoco.Renderer | None = None
        self._cache: tuple[float, np.ndarray] | None = None
        f = 0.5 * height / np.tan(0.5 * fovy)
        u, v = np.meshgrid(np.arange(width) + 0.5, np.arange(height) + 0.5)
        self._rays = np.stack([(u - width / 2) / f, -(v - height / 2) / f, -np.ones_like(u)], axis=-1)

    @classmethod
    def board(cls, name: str, cell: Cell, model: mujoco.MjModel, data: mujoco.MjData, noise: Callable[[str], np.random.Generator],
              noise_sigma: float) -> DepthCamera:
        """The camera's coarse stream, which the log and the viewer sample, with the faults' depth noise."""
        c = cell.camera
        return cls(name, model, data, noise, camera="depth", width=c.width, height=c.height, fovy=c.fovy, max_range=c.max_range, sigma=noise_sigma)

    @classmethod
    def inspection(cls, name: str, cell: Cell, model: mujoco.MjModel, data: mujoco.MjData,
                   noise: Callable[[str], np.random.Generator]) -> DepthCamera:
        """The same camera's full sensor (:class:`~tactree.cell.InspectionCaptureSpec`), captured on demand."""
        c = cell.camera
        i = c.inspection
        return cls(name, model, data, noise, camera="inspection", width=i.width, height=i.height, fovy=i.fovy, max_range=c.max_range,
                   sigma=i.precision, sigma_grows=True, on_demand=True)

    def depth(self) -> np.ndarray:
        """Metric depth along the optical axis [m], shape (height, width)."""
        if self._renderer is None:
            self._renderer = self._make_renderer()
        self._renderer.update_scene(self.data, camera=self._cam)
        for flag in (mujoco.mjtRndFlag.mjRND_SHADOW, mujoco.mjtRndFlag.mjRND_REFLECTION):  # no bearing on depth, costly in software GL
            self._renderer.scene.flags[flag] = 0
        depth = self._renderer.render().astype(float)
        if self._sigma > 0:
            sigma = self._sigma * depth**2 if self._sigma_grows else self._sigma
            depth = depth + self._noise(f"camera:{self.name}").normal(0.0, 1.0, depth.shape) * sigma
        return depth

    def _make_renderer(self) -> mujoco.Renderer:
        renderer = sized_renderer(self.model, *self._size)
        renderer.enable_depth_rendering()
        return renderer

    def point_cloud(self) -> np.ndarray:
        """The points the camera sees now (one render per instant of simulated time)."""
        if self._cache is not None and self._cache[0] == self.data.time:
            return self._cache[1].copy()
        depth = self.depth()
        valid = (depth > 0) & (depth < self._max_range)
        local = self._rays[valid] * depth[valid][:, None]
        rot = self.data.cam_xmat[self._cam].reshape(3, 3)
        cloud = local @ rot.T + self.data.cam_xpos[self._cam]
        self._cache = (float(self.data.time), cloud)
        return cloud.copy()

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None

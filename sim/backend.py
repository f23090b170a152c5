"""The ``sim`` backend: the harness cell in MuJoCo, the embedded default world of tactree.

:class:`SimBackend` builds the cell (:mod:`tactree.sim.scene`) with one seeded
draw of its faults, lets the wires settle with the arms at home, tares the
wrist sensors, and then advances only when the runner calls :meth:`step`:
each tick runs ``dt / timestep`` physics steps, updating every device's
setpoints before each one. Skills never step it.

Determinism: the physics is MuJoCo's (deterministic on one machine), the
fault draw comes from the seed, and sensor noise is drawn from a generator
keyed by (seed, sensor, physics step), so a seed fixes every stream, and
reading a sensor more often (a log, a live view) changes nothing else.
"""

from __future__ import annotations

import logging
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np

from tactree.backend import Command, CommandStatus
from tactree.cell import Cell
from tactree.errors import BackendError
from tactree.faults import SimFaults
from tactree.sim.arm import SimArm
from tactree.sim.command_ledger import CommandLedger
from tactree.sim.devices import DepthCamera, SimGripper, TapingGun
from tactree.sim.fault_sample import sample_faults
from tactree.sim.finger_sensors import TaxelArray, TimeOfFlight
from tactree.sim.programmer import SimProgrammer
from tactree.sim.scene import CellScene, build_scene
from tactree.sim.stereo_camera import SimStereoPair
from tactree.sim.truth import GroundTruth

__all__ = ["SimBackend", "SETTLE_TIME"]

_log = logging.getLogger("tactree.sim")


def _route_mujoco_warnings() -> None:
    """Send MuJoCo's warnings to the ``tactree.sim`` logger instead of a MUJOCO_LOG.TXT in the working directory."""
    if mujoco.get_mju_user_warning() is None:
        mujoco.set_mju_user_warning(lambda text: _log.warning("MuJoCo: %s", text))


SETTLE_TIME = 3.0
"""Physics time the wires get to settle before the run's clock starts [s]: built straight out of the warehouse,
they come down across the board's edge and lie still on it by then."""


@dataclass
class _Clock:
    """Run time: physics time since the end of the settling."""

    data: mujoco.MjData
    start: float = 0.0

    def now(self) -> float:
        return float(self.data.time) - self.start


class SimBackend(CommandLedger):
    """The simulated harness cell; see the module docstring."""

    name = "sim"

    def __init__(self, cell: Cell, faults: SimFaults | None = None, seed: int | None = None) -> None:
        _route_mujoco_warnings()
        self.cell = cell
        self.seed = 0 if seed is None else int(seed)
        self._entropy = self.seed % 2**64  # numpy seeds are non-negative; any integer --seed works
        self.faults = faults or cell.faults or SimFaults()
        self.sample = sample_faults(self.faults, cell, np.random.default_rng([self._entropy, 0]))
        self.scene: CellScene = build_scene(cell, self.sample)
        self.model = self.scene.model
        self.data = mujoco.MjData(self.model)
        self.clock = _Clock(self.data)
        self.warnings: list[str] = []
        """Problems that did not stop the run (a video that could not be written)."""
        self._issued: list[Command] = []
        self._observers: list[Callable[[SimBackend], None]] = []
        self._step_count = 0
        self.failure: str | None = None
        """Why the world can no longer be trusted (the physics diverged), or ``None``."""
        f = self.faults
        self.arms: dict[str, SimArm] = {
            name: SimArm(parts, self.model, self.data, self._issue, self.noise, self.sample.ft_bias.get(name, np.zeros(3)), f.ft_noise)
            for name, parts in self.scene.arms.items()
        }
        self.grippers: dict[str, SimGripper] = {}
        self.tools: dict[str, TapingGun] = {}
        for name, parts in self.scene.arms.items():
            if parts.gripper is not None:
                g = parts.gripper
                taxels = TaxelArray(self.model, self.model.geom(g.pad_geom).id, self.sample.dead_taxels, f.tactile_noise,
                                    lambda n=name: self.noise(f"tactile:{n}"))
                tof = TimeOfFlight(self.model, self.model.site(g.tof_site).id, self.model.body(f"{name}/finger_a").id, f.proximity_noise,
                                   f.proximity_dropout, lambda n=name: self.noise(f"tof:{n}"))
                self.grippers[name] = SimGripper(name, g, self.model, self.data, self._issue, taxels, tof)
            if parts.gun is not None:
                self.tools["taping_gun"] = TapingGun("taping_gun", parts.gun, self.scene, self.data, self._issue)
        self.cameras = {"board": DepthCamera.board("board", cell, self.model, self.data, self.noise, f.camera_noise),
                        "inspection": DepthCamera.inspection("inspection", cell, self.model, self.data, self.noise)}
        self.stereo = ({cell.stereo.arm: SimStereoPair(cell.stereo, self.model, self.data, self.noise)}
                       if cell.stereo is not None else {})
        self.hands: dict = {}
        self.velocity_arms: dict = {}
        self.human = None
        setup = cell.programmer
        self.programmer = (SimProgrammer(cell, setup, self.seed, lambda: self.arms[setup.arm].pose().p_world)
                           if setup is not None else None)
        self.truth = GroundTruth(self.scene, self.data)
        self._settle()

    # -- set-up ----------------------------------------------------------------
    def _settle(self) -> None:
        for name, arm in self.arms.items():
            arm.hold(self.scene.arms[name].home)
        for gripper in self.grippers.values():
            gripper.control(0.0)
        for magnet in self.scene.magnets:
            self.data.actuator(magnet).ctrl = 1.0
        mujoco.mj_forward(self.model, self.data)
        for _ in range(int(round(SETTLE_TIME / self.model.opt.timestep))):
            mujoco.mj_step(self.model, self.data)
        if self.data.warning[mujoco.mjtWarning.mjWARN_BADQACC].number:
            raise BackendError(f"{self.cell.source}: the cell's physics diverged while settling; check its geometry or use `sim.fidelity: high`")
        for arm in self.arms.values():
            arm.tare()
        self.clock.start = float(self.data.time)

    def noise(self, stream: str) -> np.random.Generator:
        """A generator for sensor ``stream`` at the current physics step (same seed, stream and step → same draws)."""
        key = int.from_bytes(stream.encode()[:16].ljust(16, b"\0"), "little")
        return np.random.default_rng([self._entropy, key, self._step_count])

    def _issue(self, cmd: Command) -> Command:
        if self.failure is not None:
            cmd.status, cmd.reason = CommandStatus.FAILED, self.failure
        self._issued.append(cmd)
        return cmd

    # -- the Backend protocol ------------------------------------------------------
    def step(self, dt: float) -> None:
        n = max(1, int(round(dt / self.model.opt.timestep)))
        h = self.model.opt.timestep
        unstable = self.data.warning[mujoco.mjtWarning.mjWARN_BADQACC].number
        t_end = self.data.time + n * h
        for _ in range(n):
            t = self.data.time
            for arm in self.arms.values():
                arm.control(t)
            for gripper in self.grippers.values():
                gripper.control(h)
            mujoco.mj_step(self.model, self.data)
            self._step_count += 1
        if self.data.warning[mujoco.mjtWarning.mjWARN_BADQACC].number > unstable:
            self.data.time = t_end  # the reset zeroed it; run time must not run backwards
            self._diverged(f"the physics diverged at t = {self.clock.now():.3f} s (MuJoCo reset the world); try `sim.fidelity: high`")
        t = self.data.time
        for device in self._devices():
            device.update(t)
        for observer in list(self._observers):
            try:
                observer(self)
            except Exception as exc:  # a recorder that fails must not end the run
                self._observers.remove(observer)
                self.warnings.append(f"{exc}; recording stopped")
                _log.warning("%s; recording stopped", exc)
                closer = getattr(observer, "close", None)
                if closer is not None:
                    closer()

    def _diverged(self, reason: str) -> None:
        """MuJoCo reset an unstable simulation: nothing that was running can be trusted, so all of it fails."""
        self.failure = reason
        for cmd in self._issued:
            if not cmd.done:
                cmd.status, cmd.reason = CommandStatus.FAILED, reason
        self.stop_all()

    def add_step_observer(self, observer: Callable[[SimBackend], None]) -> None:
        """Call ``observer(backend)`` after every tick (video recorders, the interactive viewer)."""
        self._observers.append(observer)

    def _devices(self) -> tuple[SimArm | SimGripper | TapingGun | SimProgrammer, ...]:
        people = (self.programmer,) if self.programmer is not None else ()
        return (*self.arms.values(), *self.grippers.values(), *self.tools.values(), *people)

    def close(self) -> None:
        self.stop_all()
        for cam in (*self.cameras.values(), *self.stereo.values()):
            cam.close()
        for observer in self._observers:
            closer = getattr(observer, "close", None)
            if closer is not None:
                closer()
        self._observers = []


def record_video(backend: SimBackend, path: Path, camera: str = "overview", fps: int = 20) -> None:
    """Record the run to ``path`` (MP4) from ``camera`` as the backend steps."""
    from tactree.sim.video import VideoRecorder

    cameras = [backend.model.camera(i).name for i in range(backend.model.ncam)]
    if camera not in cameras:
        raise BackendError(f"unknown video camera `{camera}`; choose {', '.join(cameras)}")
    backend.add_step_observer(VideoRecorder(backend.model, path, camera, fps))

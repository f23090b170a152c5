"""A simulated UR5e: Cartesian commands planned with DLS IK, tracked by stiff joint servos, and its wrist F/T sensor.

``move_to`` and ``move_linear`` plan a straight TCP line on the arm's
kinematics-only model (:class:`~tactree.sim.ik.ArmIK`) when they are sent;
an unreachable sample fails the command at once with the reason. The two are
timed differently, and the joint setpoints are interpolated every physics
step:

* ``move_to`` (free motion) is timed by TOPP-RA
  (:func:`~tactree.planners.timing.time_parameterise`): as fast as the joint
  speed and acceleration limits allow, with the TCP no faster than the
  requested speed and accelerating at most :data:`CARTESIAN_ACCEL`, as UR's
  ``movel`` takes a tool speed and acceleration. A timing TOPP-RA cannot find
  fails the command with its reason. It succeeds once the TCP has settled
  within 1 mm of the target, or within 5 mm after half a second; further away
  it fails as held back by contact.
* ``move_linear`` (the guarded move of insertions and slides) keeps a
  trapezoidal profile at :data:`CARTESIAN_ACCEL` whose speed is lowered along
  the whole line until no joint exceeds its speed limit, so it crosses the
  contact at one constant speed; it succeeds when its setpoint has travelled
  the whole way.

``follow`` plays a joint trajectory as it is given (the way a joint
trajectory controller does, for ``tactree serve``'s FollowJointTrajectory
action): its points are interpolated linearly, and it succeeds when its last
point's time has passed. :func:`plan_motion` and :func:`settle_verdict` are
the planning and the settling rule of ``move_to``/``move_linear``, shared
with the ros2 backend, which plans on its side and sends the trajectory.

The F/T sensor reads the wrench the tool receives from the world: the
MuJoCo force/torque sensor at the flange minus the tool's own weight, tared
once at start-up as a real sensor is zeroed (so a grasped part's weight
shows), plus the sampled bias and noise.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Protocol

import mujoco
import numpy as np

from tactree.backend import Command, CommandStatus
from tactree.geometry import Pose, Wrench
from tactree.planners.timing import TimingError, time_parameterise
from tactree.sim.ik import ArmIK, LinePlan, Unreachable
from tactree.sim.scene import ArmParts
from tactree.sim.spatial import TOOL_DOWN, matrix_rpy, rpy_matrix

__all__ = ["SimArm", "CARTESIAN_ACCEL", "JOINT_ACCEL_MAX", "JointPath", "plan_motion", "settle_verdict"]

CARTESIAN_ACCEL = 0.8
"""Largest TCP acceleration of a Cartesian move [m/s²] (UR's ``movel`` defaults to 1.2 m/s²)."""
JOINT_ACCEL_MAX = (4.0,) * 6
"""Joint acceleration limits of free motion [rad/s²]. A UR5e has no published acceleration limit, only torque
limits; Universal Robots' MoveIt configuration (``ur_moveit_config``) sets 5 rad/s² on every joint as a
conservative value for time parameterisation, and this is 80 % of that."""
SETTLE_TOLERANCE = 1e-3
"""TCP distance to the target at which a ``move_to`` is done [m]."""
SETTLE_TIMEOUT = 0.5
"""Longest wait for the TCP to settle after the setpoint arrived [s]."""
BLOCKED_DISTANCE = 5e-3
"""A TCP further than this from its target after settling was held back [m]."""


class _Timing(Protocol):
    """A motion's timing: its duration [s] and its joint setpoints [rad] at a time [s] since its start.

    A TOPP-RA :class:`~tactree.planners.timing.Trajectory` for ``move_to``, a :class:`_ConstantSpeedLine` for ``move_linear``.
    """

    @property
    def duration(self) -> float: ...

    def at(self, t: float) -> np.ndarray: ...


@dataclass
class _Motion:
    command: Command
    timing: _Timing
    start: float
    guarded: bool
    target: np.ndarray
    settle_since: float | None = None


def _profile(s_total: float, v: float, a: float, t: float) -> float:
    """Distance along a trapezoidal (or triangular) profile at time ``t``."""
    t_acc = v / a
    if 2 * (0.5 * a * t_acc**2) > s_total:  # triangular
        t_acc = float(np.sqrt(s_total / a))
        v = a * t_acc
    d_acc = 0.5 * a * t_acc**2
    t_flat = (s_total - 2 * d_acc) / v
    if t <= t_acc:
        return 0.5 * a * t**2
    if t <= t_acc + t_flat:
        return d_acc + v * (t - t_acc)
    t_dec = min(t - t_acc - t_flat, t_acc)
    return min(s_total, d_acc + v * t_flat + v * t_dec - 0.5 * a * t_dec**2)


def _duration(s_total: float, v: float, a: float) -> float:
    t_acc = v / a
    if v * t_acc > s_total:
        return 2 * float(np.sqrt(s_total / a))
    return 2 * t_acc + (s_total - v * t_acc) / v


class _ConstantSpeedLine:
    """``move_linear``'s timing: one constant TCP speed along the whole line, ramped up and down at :data:`CARTESIAN_ACCEL`.

    The speed is the requested one, lowered until no joint exceeds its speed limit anywhere on the line.
    """

    def __init__(self, plan: LinePlan, speed: float, qd_max: np.ndarray) -> None:
        self.plan = plan
        s_total = float(plan.s[-1])
        if len(plan.s) > 1 and s_total > 0:
            dq_ds = np.abs(np.diff(plan.q, axis=0)) / np.diff(plan.s)[:, None]
            worst = float(np.max(dq_ds / qd_max[None, :]))
            speed = min(speed, 1.0 / worst) if worst > 0 else speed
        self.speed = speed
        self.duration = _duration(s_total, speed, CARTESIAN_ACCEL) if s_total > 0 else 0.0

    def at(self, t: float) -> np.ndarray:
        """Joint setpoints [rad] ``t`` [s] after the start."""
        plan = self.plan
        s_total = float(plan.s[-1])
        s = _profile(s_total, self.speed, CARTESIAN_ACCEL, min(t, self.duration)) if s_total > 0 else 0.0
        # Linear interpolation of all six joints at once between the two waypoints around s.
        i = int(np.clip(np.searchsorted(plan.s, s, side="right"), 1, len(plan.s) - 1))
        s0, s1 = plan.s[i - 1], plan.s[i]
        frac = min(max((s - s0) / (s1 - s0), 0.0), 1.0) if s1 > s0 else 1.0
        return plan.q[i - 1] + frac * (plan.q[i] - plan.q[i - 1])


class JointPath:
    """A joint trajectory as a controller plays it: setpoints linearly interpolated between timed points.

    Points spaced one physics ``step`` apart (within 1 µs: their times travel in whole nanoseconds) are played one per
    step, exactly as they were computed.
    """

    def __init__(self, times: np.ndarray, q: np.ndarray, step: float | None = None) -> None:
        self.times = np.asarray(times, dtype=float)
        self.q = np.asarray(q, dtype=float)
        self.duration = float(self.times[-1])
        uniform = step is not None and bool(np.all(np.abs(self.times - step * np.arange(len(self.times))) < 1e-6))
        self._step = step if uniform else None

    def at(self, t: float) -> np.ndarray:
        """Joint setpoints [rad] ``t`` [s] after the start."""
        if self._step is not None:
            return self.q[min(int(round(t / self._step)), len(self.q) - 1)].copy()
        i = int(np.clip(np.searchsorted(self.times, t, side="right"), 1, len(self.times) - 1)) if len(self.times) > 1 else 0
        if i == 0:
            return self.q[0].copy()
        t0, t1 = self.times[i - 1], self.times[i]
        frac = min(max((t - t0) / (t1 - t0), 0.0), 1.0) if t1 > t0 else 1.0
        return self.q[i - 1] + frac * (self.q[i] - self.q[i - 1])


def plan_motion(ik: ArmIK, setpoint: np.ndarray, p_goal: np.ndarray, r_goal: np.ndarray, speed: float, guarded: bool,
                timestep: float) -> _Timing:
    """The timed joint motion of ``move_to`` (free, TOPP-RA) or ``move_linear`` (``guarded``, constant speed) from
    ``setpoint`` to the TCP pose ``p_goal``/``r_goal``; raises :class:`~tactree.errors.MotionError` with the reason
    when the line cannot be reached or timed."""
    plan = ik.plan_line(setpoint, p_goal, r_goal)
    speed = max(float(speed), 1e-4)
    qd_max = np.asarray(ik.kin.qd_max)
    if guarded:
        return _ConstantSpeedLine(plan, speed, qd_max)
    return time_parameterise(plan.q, plan.s, qd_max, np.asarray(JOINT_ACCEL_MAX), speed, CARTESIAN_ACCEL, timestep)


def settle_verdict(error: float, waited: float) -> tuple[CommandStatus, str]:
    """Where a ``move_to`` stands once its setpoint arrived: the TCP ``error`` [m] from the target after ``waited`` [s].

    RUNNING while it may still settle; SUCCEEDED within :data:`SETTLE_TOLERANCE`, or within
    :data:`BLOCKED_DISTANCE` after :data:`SETTLE_TIMEOUT`; FAILED (held back by contact) beyond it.
    """
    if error <= SETTLE_TOLERANCE:
        return CommandStatus.SUCCEEDED, ""
    if waited < SETTLE_TIMEOUT:
        return CommandStatus.RUNNING, ""
    if error <= BLOCKED_DISTANCE:
        return CommandStatus.SUCCEEDED, ""
    return CommandStatus.FAILED, f"stopped {error * 1e3:.1f} mm short of its target (held back by contact)"


class SimArm:
    """Arm ``parts.name`` of a :class:`~tactree.sim.backend.SimBackend`."""

    def __init__(self, parts: ArmParts, model: mujoco.MjModel, data: mujoco.MjData, issue: Callable[[Command], Command],
                 noise: Callable[[str], np.random.Generator], bias: np.ndarray, noise_sigma: float) -> None:
        self.name = parts.name
        self.model, self.data = model, data
        self._issue, self._noise = issue, noise
        self.ik = ArmIK(parts.base_pos, parts.base_quat, parts.tcp_pos, np.array([1.0, 0, 0, 0]))
        joints = [model.joint(f"{self.name}/j{k}") for k in range(1, 7)]
        self._qadr = np.array([j.qposadr[0] for j in joints])
        self._act = np.array([model.actuator(f"{self.name}/j{k}").id for k in range(1, 7)])
        self._tcp = model.site(f"{self.name}/tcp").id
        self._ft_site = model.site(f"{self.name}/ft").id
        self._flange = model.body(f"{self.name}/flange").id
        self._force_adr = model.sensor(f"{self.name}/ft_force").adr[0]
        self._torque_adr = model.sensor(f"{self.name}/ft_torque").adr[0]
        self._bias = np.asarray(bias, dtype=float)
        self._noise_sigma = noise_sigma
        self._motion: _Motion | None = None
        self._setpoint = data.qpos[self._qadr].copy()
        self._tare_mass = 0.0
        self._tare_com = np.zeros(3)

    # -- set-up ----------------------------------------------------------------
    def hold(self, q: np.ndarray) -> None:
        """Put the arm at ``q`` [rad] and hold it there (before the run starts)."""
        self.data.qpos[self._qadr] = q
        self._setpoint = np.array(q, dtype=float)
        self.data.ctrl[self._act] = q

    def tare(self) -> None:
        """Zero the F/T sensor with the tool as it is now (empty gripper, at rest)."""
        self._tare_mass = float(self.model.body_subtreemass[self._flange])
        rot = self.data.site_xmat[self._ft_site].reshape(3, 3)
        self._tare_com = rot.T @ (self.data.subtree_com[self._flange] - self.data.site_xpos[self._ft_site])

    # -- the Arm protocol --------------------------------------------------------
    def joints(self) -> np.ndarray:
        """Measured joint angles [rad]."""
        return self.data.qpos[self._qadr].copy()

    def pose(self) -> Pose:
        p = self.data.site_xpos[self._tcp]
        rot = self.data.site_xmat[self._tcp].reshape(3, 3) @ TOOL_DOWN.T
        return Pose((float(p[0]), float(p[1]), float(p[2])), matrix_rpy(rot))

    def wrench(self) -> Wrench:
        rot = self.data.site_xmat[self._ft_site].reshape(3, 3)
        f_sensor = rot @ self.data.sensordata[self._force_adr:self._force_adr + 3]
        t_sensor = rot @ self.data.sensordata[self._torque_adr:self._torque_adr + 3]
        weight = self._tare_mass * self.model.opt.gravity
        force = -f_sensor - weight + self._bias
        torque = -t_sensor - np.cross(rot @ self._tare_com, weight)
        if self._noise_sigma > 0:
            rng = self._noise(f"ft:{self.name}")
            force = force + rng.normal(0.0, self._noise_sigma, 3)
        return Wrench(tuple(float(v) for v in force), tuple(float(v) for v in torque))  # type: ignore[arg-type]

    def move_to(self, target: Pose, speed: float) -> Command:
        rot = rpy_matrix(target.rpy_world) @ TOOL_DOWN
        return self._start("move_to", np.asarray(target.p_world, dtype=float), rot, speed, guarded=False)

    def move_linear(self, direction: Sequence[float], speed: float, max_travel: float) -> Command:
        d = np.asarray(direction, dtype=float)
        d = d / np.linalg.norm(d)
        p, rot = self.ik.fk(self._setpoint)
        return self._start("move_linear", p + d * max_travel, rot, speed, guarded=True)

    def stop(self) -> None:
        if self._motion is not None:
            self._motion.command.cancel()
            self._motion = None
        self._setpoint = self.data.qpos[self._qadr].copy()
        self.data.ctrl[self._act] = self._setpoint

    def follow(self, times: np.ndarray, q: np.ndarray) -> Command:
        """Play the joint trajectory ``q`` (points, 6) [rad] at ``times`` (points,) [s] from now; it succeeds when the
        last point's time has passed (the FollowJointTrajectory action of ``tactree serve``)."""
        cmd = self._begin("follow_joint_trajectory", q[-1])
        if not cmd.done:
            self._motion = _Motion(cmd, JointPath(times, q, float(self.model.opt.timestep)), float(self.data.time), True, np.zeros(3))
        return cmd

    @property
    def setpoint(self) -> np.ndarray:
        """The joint servos' current setpoints [rad]."""
        return self._setpoint.copy()

    # -- motion ----------------------------------------------------------------
    def _begin(self, kind: str, goal: np.ndarray) -> Command:
        """Issue a new motion command, cancelling the running one."""
        cmd = self._issue(Command(self.name, kind, details={"target": tuple(float(v) for v in goal)}))
        if self._motion is not None:
            self._motion.command.cancel()
            self._motion = None
        return cmd

    def _start(self, kind: str, p_goal: np.ndarray, r_goal: np.ndarray, speed: float, guarded: bool) -> Command:
        cmd = self._begin(kind, p_goal)
        if cmd.done:
            return cmd
        try:
            timing = plan_motion(self.ik, self._setpoint, p_goal, r_goal, speed, guarded, float(self.model.opt.timestep))
        except (Unreachable, TimingError) as exc:
            cmd.status, cmd.reason = CommandStatus.FAILED, f"{self.name} arm: {exc}"
            return cmd
        self._motion = _Motion(cmd, timing, float(self.data.time), guarded, p_goal)
        return cmd

    def control(self, t: float) -> None:
        """Set the joint servos' setpoints for physics time ``t`` (called every physics step)."""
        m = self._motion
        if m is None or m.command.done:
            return
        q = m.timing.at(t - m.start)
        self._setpoint = q
        self.data.ctrl[self._act] = q

    def update(self, t: float) -> None:
        """Finish or fail the running motion (called once per tick, after the physics steps)."""
        m = self._motion
        if m is None:
            return
        if m.command.done:
            self._motion = None
            return
        if t - m.start < m.timing.duration - 1e-9:
            return
        if m.guarded:
            m.command.status = CommandStatus.SUCCEEDED
            self._motion = None
            return
        error = float(np.linalg.norm(self.data.site_xpos[self._tcp] - m.target))
        m.settle_since = t if m.settle_since is None else m.settle_since
        status, reason = settle_verdict(error, t - m.settle_since)
        if status is not CommandStatus.RUNNING:
            m.command.status = status
            m.command.reason = f"{self.name} arm {reason}" if reason else ""
        if m.command.done:
            self._motion = None

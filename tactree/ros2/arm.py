"""An arm of the ros2 backend: a UR arm behind a FollowJointTrajectory action, planned as the in-process arm plans.

Each motion is planned here with :func:`~tactree.sim.arm.plan_motion` on the UR5e's kinematics from the cell file and
sampled at the cell's physics step (in lock-step, at the very instants the simulation's clock will reach; a real cell:
every 2 ms), the setpoint it starts from is the trajectory controller's reference, the TCP pose the robot's own, and
the wrench is turned from the sensor frame into the world frame with the forward kinematics of the joint states.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from control_msgs.action import FollowJointTrajectory
from control_msgs.msg import JointTrajectoryControllerState
from geometry_msgs.msg import PoseStamped, WrenchStamped
from rclpy.action import ActionClient
from sensor_msgs.msg import JointState
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from tactree.backend import Command, CommandStatus
from tactree.cell import ArmMount
from tactree.errors import MotionError
from tactree.geometry import Pose, Wrench
from tactree.ros2 import names as rn
from tactree.ros2.goals import GoalCommand, wait_for_action
from tactree.ros2.messages import pose_of, to_duration
from tactree.sim.arm import plan_motion, settle_verdict
from tactree.sim.end_effectors import tool_tcp
from tactree.sim.ik import ArmIK
from tactree.sim.spatial import TOOL_DOWN, quat_from_rpy, rpy_matrix

if TYPE_CHECKING:
    from tactree.ros2.backend import Ros2Backend

__all__ = ["Ros2Arm"]


class Ros2Arm:
    """A UR arm behind a FollowJointTrajectory action, planned as :class:`~tactree.sim.arm.SimArm` plans."""

    def __init__(self, backend: Ros2Backend, name: str, mount: ArmMount, names: rn.ArmNames) -> None:
        self.name, self._backend, self._names = name, backend, names
        self.ik = ArmIK(np.asarray(mount.base.xyz, dtype=float), quat_from_rpy(mount.base.rpy), tool_tcp(mount.tool), np.array([1.0, 0, 0, 0]))
        self._client = ActionClient(backend.node, FollowJointTrajectory, names.trajectory)
        backend.subscribe(JointState, names.joint_states)
        backend.subscribe(WrenchStamped, names.wrench)
        backend.subscribe(JointTrajectoryControllerState, names.controller_state)
        backend.subscribe(PoseStamped, names.tcp_pose)
        self.topics = (names.joint_states, names.wrench, names.controller_state, names.tcp_pose)
        self._motion: _ArmMotion | None = None

    def wait_for_server(self, timeout: float) -> None:
        wait_for_action(self._client, self._names.trajectory, timeout)

    def joints(self) -> np.ndarray:
        """Measured joint angles [rad] from the joint states, in base-to-flange order."""
        msg = self._backend.latest(self._names.joint_states)
        index = {n: k for k, n in enumerate(msg.name)}
        return np.array([msg.position[index[j]] for j in self._names.joints])

    def setpoint(self) -> np.ndarray:
        """The joint setpoints the arm holds: the start of a trajectory sent this tick, else the trajectory
        controller's reference (the last point it played; where it stopped, once cancelled)."""
        m = self._motion
        if m is not None and m.sent_tick == self._backend.ticks:
            return m.base
        msg = self._backend.latest(self._names.controller_state)
        index = {n: k for k, n in enumerate(msg.joint_names)}
        return np.array([msg.reference.positions[index[j]] for j in self._names.joints])

    def pose(self) -> Pose:
        return pose_of(self._backend.latest(self._names.tcp_pose))

    def wrench(self) -> Wrench:
        w = self._backend.latest(self._names.wrench).wrench
        rot = self.ik.fk(self.joints())[1]
        force = rot @ np.array([w.force.x, w.force.y, w.force.z])
        torque = rot @ np.array([w.torque.x, w.torque.y, w.torque.z])
        return Wrench(tuple(float(v) for v in force), tuple(float(v) for v in torque))  # type: ignore[arg-type]

    def move_to(self, target: Pose, speed: float) -> Command:
        rot = rpy_matrix(target.rpy_world) @ TOOL_DOWN
        return self._start("move_to", np.asarray(target.p_world, dtype=float), rot, speed, guarded=False)

    def move_linear(self, direction: Any, speed: float, max_travel: float) -> Command:
        d = np.asarray(direction, dtype=float)
        d = d / np.linalg.norm(d)
        p, rot = self.ik.fk(self.setpoint())
        return self._start("move_linear", p + d * max_travel, rot, speed, guarded=True)

    def stop(self) -> None:
        """Cancel the motion and hold the measured joints (a one-point trajectory, as a driver is stopped)."""
        q = self.joints()
        self._end_motion()
        self._send(GoalCommand(self.name, "hold"), np.zeros(1), q[None, :], base=q, guarded=True, target=np.zeros(3))

    def _end_motion(self) -> None:
        if self._motion is not None:
            self._motion.command.preempt()

    def _start(self, kind: str, p_goal: np.ndarray, r_goal: np.ndarray, speed: float, guarded: bool) -> Command:
        cmd = self._backend.issue(GoalCommand(self.name, kind, details={"target": tuple(float(v) for v in p_goal)}))
        base = self.setpoint()
        self._end_motion()
        if self._backend.failure is not None:
            cmd.status, cmd.reason = CommandStatus.FAILED, self._backend.failure
            return cmd
        h = self._backend.timestep
        try:
            timing = plan_motion(self.ik, base, p_goal, r_goal, speed, guarded, h)
        except MotionError as exc:
            cmd.status, cmd.reason = CommandStatus.FAILED, f"{self.name} arm: {exc}"
            return cmd
        points = max(1, math.ceil(timing.duration / h - 1e-9)) + 1
        times = np.arange(points) * h
        q = np.array([timing.at(t) for t in self._instants(points)])
        return self._send(cmd, times, q, base=base, guarded=guarded, target=p_goal)

    def _instants(self, points: int) -> list[float]:
        """The times since now at which the next ``points`` physics steps will play: the simulation's clock adds its
        step to itself, so these are the instants the in-process arm evaluates its motion at, to the last bit."""
        t0 = self._backend.physics_time
        if not self._backend.lockstep or math.isnan(t0):
            return [k * self._backend.timestep for k in range(points)]
        out, t = [], t0
        for _ in range(points):
            out.append(t - t0)
            t += self._backend.timestep
        return out

    def _send(self, cmd: GoalCommand, times: np.ndarray, q: np.ndarray, base: np.ndarray, guarded: bool, target: np.ndarray) -> GoalCommand:
        motion = _ArmMotion(cmd, base, self._backend.ticks, guarded, target)
        self._motion = motion
        traj = JointTrajectory(joint_names=list(self._names.joints),
                               points=[JointTrajectoryPoint(positions=[float(v) for v in row], time_from_start=to_duration(float(t)))
                                       for t, row in zip(times, q, strict=True)])
        goal = FollowJointTrajectory.Goal(trajectory=traj)

        def on_result(result: Any, status: int) -> None:
            if result.error_code == FollowJointTrajectory.Result.SUCCESSFUL:
                motion.completed = True
            elif cmd.status is CommandStatus.RUNNING:
                cmd.status, cmd.reason = CommandStatus.FAILED, f"{self.name} arm: {result.error_string}"

        return self._backend.send_goal(self._client, self._names.trajectory, goal, cmd, on_result)

    def update(self, t: float) -> None:
        """Finish a motion whose trajectory has played: a guarded one at once, a free one once it settles."""
        m = self._motion
        if m is None or m.command.status is not CommandStatus.RUNNING or not m.completed:
            return
        if m.guarded:
            m.command.status = CommandStatus.SUCCEEDED
            return
        error = float(np.linalg.norm(np.asarray(self.pose().p_world) - m.target))
        m.settle_since = t if m.settle_since is None else m.settle_since
        status, reason = settle_verdict(error, t - m.settle_since)
        if status is not CommandStatus.RUNNING:
            m.command.status = status
            m.command.reason = f"{self.name} arm {reason}" if reason else ""


@dataclass(eq=False)
class _ArmMotion:
    """A trajectory sent: its command, the setpoint it starts from, the tick it was sent in, how it ends."""

    command: GoalCommand
    base: np.ndarray
    sent_tick: int
    guarded: bool
    target: np.ndarray
    completed: bool = False
    """The controller has played its last point."""
    settle_since: float | None = None

"""The ``ros2`` backend: tactree's backend protocols over rclpy, against ``tactree serve`` or a real cell.

Arms are planned here, as the in-process arm plans them (:func:`~tactree.sim.arm.plan_motion` on the UR5e's
kinematics from the cell file), and sent as FollowJointTrajectory goals sampled at the controller period; the TCP
pose is the robot's own (a pose broadcaster), the wrench is turned from the sensor frame into the world frame with the
forward kinematics of the joint states.
Grippers are GripperCommand goals, the taping gun ToolCycle goals; taxels, ToF and joint states are topics.

Against a simulated cell (one that serves ``/tactree/step_world``) every tick is one lock-step: goals and cancels
sent during the tick are answered first, then the world steps, then the backend waits for each sensor stamped with the
new time and for the results of the goals that ended. Against a real cell the clock is ``/clock`` (sim time) and a
tick waits for it to advance. Every wait has a timeout; a cell that stops answering ends the run with
:class:`~tactree.errors.WorldLost` ("no /clock for 1.0 s"), and halting cancels every goal.
"""

from __future__ import annotations

import json
import math
import os
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import rclpy
from action_msgs.msg import GoalStatus
from control_msgs.action import FollowJointTrajectory, GripperCommand
from control_msgs.msg import JointTrajectoryControllerState
from geometry_msgs.msg import PoseStamped, WrenchStamped
from rcl_interfaces.msg import ParameterType
from rcl_interfaces.srv import GetParameters
from rclpy.action import ActionClient
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.serialization import deserialize_message
from rclpy.signals import SignalHandlerOptions
from rclpy.task import Future
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState, PointCloud2, Range
from std_srvs.srv import Trigger
from tactree_msgs.action import HandVelocity, ToolCycle
from tactree_msgs.msg import EmgChunk, TactileArray
from tactree_msgs.srv import DescribeHand, EmgCalibration, ResetWorld, StepWorld, Vibrate
from trajectory_msgs.msg import JointTrajectory, JointTrajectoryPoint

from tactree.backend import Command, CommandStatus
from tactree.cell import ArmMount, Cell
from tactree.errors import BackendError, MotionError, WorldLost
from tactree.faults import SimFaults
from tactree.geometry import Pose, Wrench
from tactree.ros2 import names as rn
from tactree.ros2.messages import cloud_points, pose_of, range_value, seconds, to_duration
from tactree.sim.arm import plan_motion, settle_verdict
from tactree.sim.end_effectors import tool_tcp
from tactree.sim.hand_backend import MOTORS, checked_velocity
from tactree.sim.ik import ArmIK
from tactree.sim.spatial import TOOL_DOWN, quat_from_rpy, rpy_matrix
from tactree.units import si_values

if TYPE_CHECKING:
    from tactree.ros2.bag import BagWriter

__all__ = ["Ros2Backend", "GoalCommand", "ANSWER_TIMEOUT", "CONNECT_TIMEOUT", "CONTROLLER_PERIOD"]

ANSWER_TIMEOUT = 0.5
"""Longest wait [s, wall] for any answer of a running cell: a goal's acceptance, a step, a sensor, a result."""
CONNECT_TIMEOUT = 15.0
"""Longest wait [s, wall] for a cell to appear on the ROS 2 graph when the run starts (``TACTREE_ROS2_CONNECT_TIMEOUT``
replaces it)."""
RESET_TIMEOUT = 300.0
"""Longest wait [s, wall] for a simulated cell to rebuild itself (it lets its wires settle for 3 s of physics)."""
CONTROLLER_PERIOD = 0.002
"""Sampling period of the trajectories sent to a real cell [s] (ur_robot_driver's 500 Hz); a simulated cell's own
physics time step replaces it, so that each physics step plays one point."""


@dataclass(eq=False)
class GoalCommand(Command):
    """A :class:`~tactree.backend.Command` carried by an action goal: cancelling it cancels the goal."""

    on_cancel: Callable[[], None] | None = field(default=None, repr=False)

    def cancel(self) -> None:
        if self.status is CommandStatus.RUNNING:
            self.status = CommandStatus.CANCELLED
            if self.on_cancel is not None:
                self.on_cancel()


@dataclass(eq=False)
class _Goal:
    """One goal on its way: its command, its action, and what its result does to the command."""

    command: GoalCommand
    action: str
    sent: Future
    on_result: Callable[[Any, int], None]
    handle: Any = None
    result: Future | None = None
    cancel_wanted: bool = False


class Ros2Backend:
    """A cell reached over ROS 2; see the module docstring."""

    name = "ros2"

    def __init__(self, cell: Cell, seed: int | None = None, faults: SimFaults | None = None, *,
                 connect_timeout: float | None = None) -> None:
        if connect_timeout is None:
            connect_timeout = float(os.environ.get("TACTREE_ROS2_CONNECT_TIMEOUT", CONNECT_TIMEOUT))
        self.cell = cell
        self.context = Context()
        rclpy.init(context=self.context, args=[], signal_handler_options=SignalHandlerOptions.NO)
        self.node = rclpy.create_node(f"tactree_run_{os.getpid()}", context=self.context)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(self.node)
        self.warnings: list[str] = []
        self.failure: str | None = None
        self.ticks = 0
        """Ticks (calls of :meth:`step`) so far."""
        self._now = 0.0
        self._epoch = 0.0
        self._tick_at = math.nan
        self.physics_time = math.nan
        """The simulated cell's physics time [s] after the last step (lock-step only)."""
        self._clock_seen = math.nan
        self.lockstep = False
        """Whether the cell is simulated and steps only when asked (``tactree serve``)."""
        self._cancels: list[Future] = []
        self._bag: BagWriter | None = None
        self._issued: list[Command] = []
        self._goals: list[_Goal] = []
        self._by_uuid: dict[bytes, _Goal] = {}
        self._latest: dict[str, Any] = {}
        self._counts: dict[str, int] = {}
        self.node.create_subscription(Clock, rn.CLOCK, self._on_clock, 10, raw=True)
        self._stepper = self.node.create_client(StepWorld, rn.STEP_WORLD)
        try:
            self.lockstep = self._connect(connect_timeout)
            params = self._bridge_parameters(connect_timeout) if self.lockstep else {}
            if self.lockstep and params.get("cell") != cell.name:
                raise BackendError(f"the ROS 2 cell serves cell `{params.get('cell')}`, the spec needs `{cell.name}`")
            self.timestep = float(params.get("physics_timestep", CONTROLLER_PERIOD))
            self.gripper_speed = float(params.get("gripper_speed", 0.05))
            names = rn.all_arm_names(cell)
            self.arms: dict[str, Ros2Arm] = {a: Ros2Arm(self, a, m, names[a]) for a, m in cell.arms.items()}
            self.grippers: dict[str, Ros2Gripper] = {a: Ros2Gripper(self, a, names[a]) for a, m in cell.arms.items() if m.tool == "gripper"}
            gun_arms = [a for a, m in cell.arms.items() if m.tool == "taping_gun"]
            self.tools: dict[str, Ros2Tool] = {"taping_gun": Ros2Tool(self, names[gun_arms[0]])} if gun_arms else {}
            self.cameras = {"board": Ros2Camera(self, "board")} if cell.board is not None else {}
            self.hands: dict[str, Ros2Hand] = {"hand": Ros2Hand(self, connect_timeout)} if cell.hand is not None else {}
            self.human: Ros2Human | None = Ros2Human(self, connect_timeout) if cell.hand is not None else None
            for device in self._devices():
                device.wait_for_server(connect_timeout)
            if self.lockstep:
                self._reset(0 if seed is None else int(seed), faults, connect_timeout)
                self._lockstep(0.0)
            else:
                self._until(lambda: all(t in self._latest for t in self._sensor_topics()), connect_timeout,
                            "no sensor data from the cell")
                self._epoch = self._now
        except BaseException:
            self._shutdown()
            raise
        self.clock = self

    # -- connection ----------------------------------------------------------------
    def _connect(self, timeout: float) -> bool:
        """Wait for a cell: a simulated one (its step service) or a real one (``/clock``); True for the first."""
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            if self._stepper.service_is_ready():
                return True
            if not math.isnan(self._clock_seen):
                return False
            self.executor.spin_once(timeout_sec=0.05)
        raise BackendError(f"no ROS 2 cell answered within {timeout:g} s: no {rn.STEP_WORLD} service and no {rn.CLOCK} "
                           f"(start one with `tactree serve CELL`; ROS_DOMAIN_ID={os.environ.get('ROS_DOMAIN_ID', '0')})")

    def _bridge_parameters(self, timeout: float) -> dict[str, Any]:
        """What the bridge says of itself: the cell it serves, its physics time step, its gripper speed."""
        client = self.node.create_client(GetParameters, f"/{rn.BRIDGE_NODE}/get_parameters")
        if not client.wait_for_service(timeout_sec=timeout):
            raise BackendError(f"the cell bridge `{rn.BRIDGE_NODE}` serves no parameters")
        keys = ["cell", "physics_timestep", "gripper_speed"]
        answer = self._call(client, GetParameters.Request(names=keys), ANSWER_TIMEOUT * 5, "the cell bridge's parameters")
        values = {}
        for key, value in zip(keys, answer.values, strict=True):
            values[key] = value.string_value if value.type == ParameterType.PARAMETER_STRING else value.double_value
        return values

    def _reset(self, seed: int, faults: SimFaults | None, timeout: float) -> None:
        """Rebuild the simulated cell with the run's seed and faults (none: the ones the bridge was started with)."""
        client = self.node.create_client(ResetWorld, rn.RESET_WORLD)
        if not client.wait_for_service(timeout_sec=timeout):
            raise BackendError(f"the cell bridge serves no {rn.RESET_WORLD}")
        request = ResetWorld.Request(seed=seed, faults=json.dumps(si_values(faults)) if faults is not None else "")
        answer = self._call(client, request, RESET_TIMEOUT, "the cell's reset")
        if not answer.success:
            raise BackendError(f"the cell could not be reset: {answer.message}")

    # -- waiting -------------------------------------------------------------------
    def _until(self, done: Callable[[], bool], timeout: float, what: str) -> None:
        """Spin until ``done()``; after ``timeout`` [s, wall] the world is lost, for ``what`` (at once if it already is)."""
        if self.failure is not None:
            raise WorldLost(self.failure)
        end = time.monotonic() + timeout
        while not done():
            left = end - time.monotonic()
            if left <= 0:
                raise WorldLost(f"{what} for {timeout:g} s")
            self.executor.spin_once(timeout_sec=min(left, 0.05))

    def _call(self, client: Any, request: Any, timeout: float, what: str) -> Any:
        future = client.call_async(request)
        self._until(future.done, timeout, f"no answer from {what}")
        return future.result()

    def _subscribe(self, msg_type: Any, topic: str, each: Callable[[Any], None] | None = None) -> None:
        """Keep the latest message of ``topic`` (and hand each to ``each``); it arrives serialized, as DDS carried it,
        for the bag."""
        name = f"{msg_type.__module__.split('.')[0]}/msg/{msg_type.__name__}"

        def keep(raw: bytes) -> None:
            msg = deserialize_message(raw, msg_type)
            self._latest[topic] = msg
            self._counts[topic] = self._counts.get(topic, 0) + 1
            if each is not None:
                each(msg)
            if self._bag is not None:
                self._bag.write(topic, name, _ns(msg.header.stamp), raw)

        self.node.create_subscription(msg_type, topic, keep, 10, raw=True)

    def record_bag(self, path: Path) -> None:
        """Write every message received from now on into the rosbag2 directory ``path`` (:mod:`tactree.ros2.bag`)."""
        from tactree.ros2.bag import BagWriter

        self._bag = BagWriter(path)

    def latest(self, topic: str) -> Any:
        msg = self._latest.get(topic)
        if msg is None:
            raise WorldLost(f"no message on {topic}")
        return msg

    def _devices(self) -> tuple[Any, ...]:
        """Every device that can be moving: arms, grippers, tools, hands."""
        return (*self.arms.values(), *self.grippers.values(), *self.tools.values(), *self.hands.values())

    def _sensor_topics(self) -> list[str]:
        return [t for d in (*self._devices(), *([self.human] if self.human is not None else [])) for t in d.topics]

    def _on_clock(self, raw: bytes) -> None:
        msg = deserialize_message(raw, Clock)
        self._clock_seen = time.monotonic()
        if self._bag is not None:
            self._bag.write(rn.CLOCK, "rosgraph_msgs/msg/Clock", _ns(msg.clock), raw)
        if not self.lockstep:  # in lock-step the time is the step's answer
            self._now = seconds(msg.clock)

    # -- goals ---------------------------------------------------------------------
    def send_goal(self, client: ActionClient, action: str, goal: Any, command: GoalCommand,
                  on_result: Callable[[Any, int], None]) -> GoalCommand:
        """Send ``goal`` for ``command``; ``on_result(result, status)`` settles the command when its result comes."""
        if self.failure is not None:
            command.status, command.reason = CommandStatus.FAILED, self.failure
            return command
        record = _Goal(command, action, client.send_goal_async(goal), on_result)
        command.on_cancel = lambda: self._cancel(record)
        self._goals.append(record)
        return command

    def issue(self, command: GoalCommand) -> GoalCommand:
        """Track ``command`` for :meth:`active_commands` and :meth:`stop_all`."""
        self._issued.append(command)
        return command

    def _cancel(self, record: _Goal) -> None:
        record.cancel_wanted = True
        if record.handle is not None:
            self._cancels.append(record.handle.cancel_goal_async())

    def _flush(self) -> None:
        """Wait until every goal sent and every cancel asked for this tick is answered."""
        for record in self._goals:
            if record.handle is not None:
                continue
            self._until(record.sent.done, ANSWER_TIMEOUT, f"no answer from {record.action}")
            record.handle = record.sent.result()
            if not record.handle.accepted:
                if record.command.status is CommandStatus.RUNNING:
                    record.command.status, record.command.reason = CommandStatus.FAILED, f"{record.action} rejected the goal"
                continue
            self._by_uuid[bytes(record.handle.goal_id.uuid)] = record
            record.result = record.handle.get_result_async()
            if record.cancel_wanted:
                self._cancels.append(record.handle.cancel_goal_async())
        for future in self._cancels:
            self._until(future.done, ANSWER_TIMEOUT, "no answer to a cancel")
        self._cancels.clear()
        self._goals = [g for g in self._goals if g.handle.accepted]

    def _settle(self, record: _Goal) -> None:
        if record.result is None:
            return
        self._until(record.result.done, ANSWER_TIMEOUT, f"no result from {record.action}")
        answer = record.result.result()
        record.on_result(answer.result, answer.status)
        self._by_uuid.pop(bytes(record.handle.goal_id.uuid), None)
        self._goals.remove(record)

    # -- the Backend protocol ---------------------------------------------------------
    def now(self) -> float:
        """Run time [s]: the simulated cell's own (which its reset restarts), or a real cell's ``/clock`` since the run
        connected."""
        return self._now - self._epoch

    def step(self, dt: float) -> None:
        if self.failure is not None:
            raise WorldLost(self.failure)
        try:
            self._flush()
            if self.lockstep:
                self._lockstep(dt)
            else:
                # Ticks on the cell's clock at fixed instants, so that a slow tick is caught up and the rate kept.
                self._tick_at = (self._now if math.isnan(self._tick_at) else self._tick_at) + dt
                target = self._tick_at
                self._until(lambda: self._now >= target - 1e-9, ANSWER_TIMEOUT + dt, f"no {rn.CLOCK}")
                for record in [g for g in self._goals if g.result is not None and g.result.done()]:
                    self._settle(record)
        except WorldLost as exc:
            self._lost(str(exc))
            raise
        self.ticks += 1
        t = self.now()
        for arm in self.arms.values():
            arm.update(t)

    def _lockstep(self, dt: float) -> None:
        future = self._stepper.call_async(StepWorld.Request(duration=to_duration(dt)))
        self._until(future.done, ANSWER_TIMEOUT, f"no {rn.CLOCK}")
        answer = future.result()
        stamp = answer.time
        self._now, self.physics_time = answer.run_time, answer.physics_time
        self._until(lambda: all(self._stamped(t, stamp) for t in self._sensor_topics()), ANSWER_TIMEOUT,
                    "no sensor data at the new time")
        for uuid in answer.ended_goals:
            record = self._by_uuid.get(bytes(uuid.uuid))
            if record is not None:
                self._settle(record)
        if answer.failure and self.failure is None:
            self._fail_all(answer.failure)

    def _stamped(self, topic: str, stamp: Any) -> bool:
        msg = self._latest.get(topic)
        return msg is not None and msg.header.stamp.sec == stamp.sec and msg.header.stamp.nanosec == stamp.nanosec

    def _fail_all(self, reason: str) -> None:
        self.failure = reason
        for cmd in self._issued:
            if not cmd.done:
                cmd.status, cmd.reason = CommandStatus.FAILED, reason

    def _lost(self, reason: str) -> None:
        """The cell stopped answering: every command fails with ``reason``, nothing more is sent."""
        self._fail_all(reason)
        self._goals.clear()
        self._cancels.clear()

    def active_commands(self) -> list[Command]:
        self._issued = [c for c in self._issued if not c.done]
        return list(self._issued)

    def stop_all(self) -> None:
        """Stop every device and cancel every goal, and wait until the cell has them (unless it is gone)."""
        for device in self._devices():
            device.stop()
        if self.human is not None:
            self.human.stop()
        for cmd in self._issued:
            cmd.cancel()
        if self.failure is None:
            try:
                self._flush()
                if self.lockstep:
                    self._lockstep(0.0)
            except WorldLost as exc:
                self._lost(str(exc))
                self.warnings.append(f"the cell did not confirm the stop: {exc}")

    def close(self) -> None:
        self.stop_all()
        if self._bag is not None:
            self._bag.close()
        self._shutdown()

    def _shutdown(self) -> None:
        self.executor.shutdown(timeout_sec=1.0)
        self.node.destroy_node()
        if self.context.ok():
            rclpy.shutdown(context=self.context)


class Ros2Arm:
    """A UR arm behind a FollowJointTrajectory action, planned as :class:`~tactree.sim.arm.SimArm` plans."""

    def __init__(self, backend: Ros2Backend, name: str, mount: ArmMount, names: rn.ArmNames) -> None:
        self.name, self._backend, self._names = name, backend, names
        self.ik = ArmIK(np.asarray(mount.base.xyz, dtype=float), quat_from_rpy(mount.base.rpy), tool_tcp(mount.tool), np.array([1.0, 0, 0, 0]))
        self._client = ActionClient(backend.node, FollowJointTrajectory, names.trajectory)
        backend._subscribe(JointState, names.joint_states)
        backend._subscribe(WrenchStamped, names.wrench)
        backend._subscribe(JointTrajectoryControllerState, names.controller_state)
        backend._subscribe(PoseStamped, names.tcp_pose)
        self.topics = (names.joint_states, names.wrench, names.controller_state, names.tcp_pose)
        self._motion: _ArmMotion | None = None

    def wait_for_server(self, timeout: float) -> None:
        if not self._client.wait_for_server(timeout_sec=timeout):
            raise BackendError(f"no FollowJointTrajectory server at {self._names.trajectory}")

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
        m = self._motion
        if m is not None and m.command.status is CommandStatus.RUNNING:
            m.command.status = CommandStatus.CANCELLED  # the next goal preempts it on the cell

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


class Ros2Gripper:
    """A gripper behind a GripperCommand action, with the sensorized finger's taxels and ToF as topics."""

    def __init__(self, backend: Ros2Backend, name: str, names: rn.ArmNames) -> None:
        self.name, self._backend, self._names = name, backend, names
        self._client = ActionClient(backend.node, GripperCommand, names.gripper)
        backend._subscribe(TactileArray, names.tactile)
        backend._subscribe(Range, names.proximity)
        self.topics = (names.tactile, names.proximity)
        self._command: GoalCommand | None = None
        self._warned = False

    def wait_for_server(self, timeout: float) -> None:
        if not self._client.wait_for_server(timeout_sec=timeout):
            raise BackendError(f"no GripperCommand server at {self._names.gripper}")

    def width(self) -> float:
        msg = self._backend.latest(self._names.joint_states)
        return float(msg.position[list(msg.name).index(self._names.gripper_joint)])

    def move(self, width: float, speed: float, max_force: float) -> Command:
        if self._command is not None and self._command.status is CommandStatus.RUNNING:
            self._command.status = CommandStatus.CANCELLED  # the new goal preempts it on the cell
        if abs(speed - self._backend.gripper_speed) > 1e-9 and not self._warned:
            self._warned = True
            self._backend.warnings.append(f"{self.name} gripper: GripperCommand carries no speed; the driver closes at "
                                          f"{self._backend.gripper_speed:g} m/s, not the {speed:g} m/s asked")
        cmd = self._backend.issue(GoalCommand(self.name, "move", details={"width": width, "max_force": max_force}))
        self._command = cmd
        goal = GripperCommand.Goal()
        goal.command.position, goal.command.max_effort = float(width), float(max_force)

        def on_result(result: Any, status: int) -> None:
            if cmd.status is not CommandStatus.RUNNING:
                return
            if result.stalled:
                cmd.details["stalled_at"] = float(result.position)
            if status == GoalStatus.STATUS_SUCCEEDED:
                cmd.status = CommandStatus.SUCCEEDED
            else:
                cmd.status, cmd.reason = CommandStatus.FAILED, f"{self.name} gripper: goal ended without reaching {width:g} m"

        return self._backend.send_goal(self._client, self._names.gripper, goal, cmd, on_result)

    def tactile(self) -> np.ndarray:
        msg = self._backend.latest(self._names.tactile)
        return np.asarray(msg.voltages, dtype=float).reshape(msg.rows, msg.cols)

    def proximity(self) -> float | None:
        return range_value(self._backend.latest(self._names.proximity))

    def stop(self) -> None:
        if self._command is not None:
            self._command.cancel()
            self._command = None


class Ros2Tool:
    """The taping gun behind a ToolCycle action."""

    def __init__(self, backend: Ros2Backend, names: rn.ArmNames) -> None:
        self.name, self._backend, self._names = "taping_gun", backend, names
        self._client = ActionClient(backend.node, ToolCycle, names.tool)
        self.topics: tuple[str, ...] = ()
        self._command: GoalCommand | None = None

    def wait_for_server(self, timeout: float) -> None:
        if not self._client.wait_for_server(timeout_sec=timeout):
            raise BackendError(f"no ToolCycle server at {self._names.tool}")

    def trigger(self, at: str) -> Command:
        if self._command is not None and self._command.status is CommandStatus.RUNNING:
            self._command.status = CommandStatus.CANCELLED
        cmd = self._backend.issue(GoalCommand(self.name, "trigger", details={"at": at}))
        self._command = cmd

        def on_result(result: Any, status: int) -> None:
            if cmd.status is not CommandStatus.RUNNING:
                return
            if result.success:
                cmd.status = CommandStatus.SUCCEEDED
            else:
                cmd.status, cmd.reason = CommandStatus.FAILED, result.message

        return self._backend.send_goal(self._client, self._names.tool, ToolCycle.Goal(frame=at), cmd, on_result)

    def stop(self) -> None:
        if self._command is not None:
            self._command.cancel()
            self._command = None


class Ros2Camera:
    """A depth camera that captures on request (a Trigger service) and publishes the cloud it took."""

    def __init__(self, backend: Ros2Backend, name: str) -> None:
        self.name, self._backend = name, backend
        self._client = backend.node.create_client(Trigger, rn.camera_capture(name))
        self._topic = rn.camera_points(name)
        backend._subscribe(PointCloud2, self._topic)

    def point_cloud(self) -> np.ndarray:
        """A fresh capture; once the cell is lost, the last cloud it sent (or none)."""
        backend = self._backend
        if backend.failure is not None:
            last = backend._latest.get(self._topic)
            return cloud_points(last) if last is not None else np.zeros((0, 3))
        before = backend._counts.get(self._topic, 0)
        answer = backend._call(self._client, Trigger.Request(), ANSWER_TIMEOUT, f"{self.name} camera's capture")
        if not answer.success:
            raise BackendError(f"{self.name} camera: {answer.message}")
        backend._until(lambda: backend._counts.get(self._topic, 0) > before, ANSWER_TIMEOUT, f"no cloud on {self._topic}")
        return cloud_points(backend.latest(self._topic))


def _ns(stamp: Any) -> int:
    return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)


class Ros2Hand:
    """A hand behind a HandVelocity action (a velocity until cancelled or replaced), its readings a topic and its
    description a service (:class:`~tactree.backend.Hand`)."""

    def __init__(self, backend: Ros2Backend, timeout: float) -> None:
        self.name, self._backend = "hand", backend
        self._client = ActionClient(backend.node, HandVelocity, rn.HAND_VELOCITY)
        backend._subscribe(TactileArray, rn.HAND_TACTILE)
        self.topics = (rn.HAND_TACTILE,)
        describe = backend.node.create_client(DescribeHand, rn.HAND_DESCRIBE)
        if not describe.wait_for_service(timeout_sec=timeout):
            raise BackendError(f"the cell describes no hand at {rn.HAND_DESCRIBE}")
        d = backend._call(describe, DescribeHand.Request(), timeout, "the hand's description")
        self.fingers = tuple(d.fingers)
        self.features = int(d.features)
        self.synergy = np.asarray(d.synergy, dtype=float)
        self.joint_fingers = np.asarray(d.joint_fingers, dtype=int)
        self.pad_normals = np.asarray(d.pad_normals, dtype=float).reshape(-1, 3) if len(d.pad_normals) else None
        self.taxel_pitch = None if math.isnan(d.taxel_pitch) else float(d.taxel_pitch)
        self._command: GoalCommand | None = None

    def wait_for_server(self, timeout: float) -> None:
        if not self._client.wait_for_server(timeout_sec=timeout):
            raise BackendError(f"no HandVelocity server at {rn.HAND_VELOCITY}")

    def tactile(self) -> np.ndarray:
        msg = self._backend.latest(rn.HAND_TACTILE)
        return np.asarray(msg.voltages, dtype=float).reshape(msg.rows, msg.cols)

    def set_velocity(self, velocity: np.ndarray) -> None:
        v = checked_velocity(velocity, self.synergy.size)
        self._drive(v)

    def _drive(self, v: np.ndarray) -> GoalCommand:
        if self._command is not None and self._command.status is CommandStatus.RUNNING:
            self._command.status = CommandStatus.CANCELLED  # the next goal replaces it on the cell
        cmd = GoalCommand(self.name, "velocity")
        self._command = cmd
        return self._backend.send_goal(self._client, rn.HAND_VELOCITY, HandVelocity.Goal(velocity=[float(x) for x in v]), cmd,
                                       lambda result, status: None)

    def stop(self) -> None:
        """Hold every joint where it is: the running velocity goal cancelled (a zero one sent first if none runs)."""
        cmd = self._command if self._command is not None and self._command.status is CommandStatus.RUNNING else self._drive(np.zeros(self.synergy.size))
        cmd.cancel()
        self._command = None


class Ros2Human:
    """The operator's armband (:class:`~tactree.backend.HumanInterface`): sEMG chunks on a topic, the calibration and
    the vibration motors as services."""

    def __init__(self, backend: Ros2Backend, timeout: float) -> None:
        self._backend = backend
        self._chunks: list[np.ndarray] = []
        self._channels = 0
        backend._subscribe(EmgChunk, rn.HUMAN_EMG, self._keep)
        self.topics = (rn.HUMAN_EMG,)
        self._calibration = backend.node.create_client(EmgCalibration, rn.HUMAN_CALIBRATION)
        self._vibrate = backend.node.create_client(Vibrate, rn.HUMAN_VIBRATE)
        for client, name in ((self._calibration, rn.HUMAN_CALIBRATION), (self._vibrate, rn.HUMAN_VIBRATE)):
            if not client.wait_for_service(timeout_sec=timeout):
                raise BackendError(f"the cell serves no {name}")

    def _keep(self, msg: Any) -> None:
        self._channels = int(msg.channels)
        self._chunks.append(np.asarray(msg.samples, dtype=float).reshape(-1, msg.channels))

    def emg(self) -> np.ndarray:
        out = np.concatenate(self._chunks) if self._chunks else np.zeros((0, self._channels))
        self._chunks = []
        return out

    def calibration(self) -> tuple[np.ndarray, np.ndarray]:
        answer = self._backend._call(self._calibration, EmgCalibration.Request(), ANSWER_TIMEOUT * 5, "the armband's calibration")
        return np.asarray(answer.samples, dtype=float).reshape(-1, answer.channels), np.asarray(answer.cues)

    def vibrate(self, pattern: str, intensity: float) -> Command:
        answer = self._backend._call(self._vibrate, Vibrate.Request(pattern=pattern, intensity=float(intensity)), ANSWER_TIMEOUT,
                                     "the vibration motors")
        if not answer.success:
            raise BackendError(answer.message)
        return Command("human", "vibrate", CommandStatus.SUCCEEDED)

    def stop(self) -> None:
        if self._backend.failure is None:
            for motor in MOTORS:
                self.vibrate(motor, 0.0)

"""The ``ros2`` backend: tactree's backend protocols over rclpy, against ``tactree serve`` or a real cell.

This module is the connection: finding the cell, its reset, the lock-step, the goals on their way and every wait.
The devices are :mod:`~tactree.ros2.arm` (FollowJointTrajectory), :mod:`~tactree.ros2.devices` (GripperCommand,
ToolCycle, the camera's capture) and :mod:`~tactree.ros2.hand` (a hand cell's hand and armband).

Against a simulated cell (one that serves ``/tactree/step_world``) every tick is one lock-step: goals and cancels
sent during the tick are answered first, then the world steps, then the backend waits for each sensor stamped with the
new time and for the results of the goals that ended. Against a real cell the clock is ``/clock`` (sim time) and a
tick waits for it to advance. Every wait has a timeout; a cell that stops answering ends the run with
:class:`~tactree.errors.WorldLost` ("no /clock for 0.5 s"), and halting cancels every goal.
"""

from __future__ import annotations

import json
import math
import os
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any

import rclpy
from rcl_interfaces.msg import ParameterType
from rcl_interfaces.srv import GetParameters
from rclpy.action import ActionClient
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.serialization import deserialize_message
from rclpy.signals import SignalHandlerOptions
from rclpy.task import Future
from rosgraph_msgs.msg import Clock
from tactree_msgs.srv import ResetWorld, StepWorld

from tactree.backend import Command, CommandStatus
from tactree.cell import Cell
from tactree.errors import BackendError, WorldLost
from tactree.faults import SimFaults
from tactree.ros2 import names as rn
from tactree.ros2.arm import Ros2Arm
from tactree.ros2.devices import Ros2Camera, Ros2Gripper, Ros2Tool
from tactree.ros2.goals import GoalCommand, answer_timeout
from tactree.ros2.hand import Ros2Hand, Ros2Human
from tactree.ros2.messages import seconds, to_duration
from tactree.sim.command_ledger import CommandLedger
from tactree.units import si_values

if TYPE_CHECKING:
    from tactree.ros2.bag import BagWriter

__all__ = ["Ros2Backend", "CONNECT_TIMEOUT", "CONTROLLER_PERIOD"]

CONNECT_TIMEOUT = 15.0
"""Longest wait [s, wall] for a cell to appear on the ROS 2 graph when the run starts (``TACTREE_ROS2_CONNECT_TIMEOUT``
replaces it)."""
REAL_CELL_GRACE = 2.0
"""How long a cell's ``/clock`` must be heard with no step service before the cell counts as real [s, wall]."""
RESET_TIMEOUT = 300.0
"""Longest wait [s, wall] for a simulated cell to rebuild itself (it lets its wires settle for 3 s of physics)."""
CONTROLLER_PERIOD = 0.002
"""Sampling period of the trajectories sent to a real cell [s] (ur_robot_driver's 500 Hz); a simulated cell's own
physics time step replaces it, so that each physics step plays one point."""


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

class Ros2Backend(CommandLedger):
    """A cell reached over ROS 2; see the module docstring."""

    name = "ros2"

    def __init__(self, cell: Cell, seed: int | None = None, faults: SimFaults | None = None, *,
                 connect_timeout: float | None = None) -> None:
        if connect_timeout is None:
            connect_timeout = float(os.environ.get("TACTREE_ROS2_CONNECT_TIMEOUT", CONNECT_TIMEOUT))
        self.cell = cell
        self.answer_timeout = answer_timeout()
        """Longest wait [s, wall] for any answer of the running cell (see :func:`~tactree.ros2.goals.answer_timeout`)."""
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
            self.cameras = {"board": Ros2Camera(self, "board"), "inspection": Ros2Camera(self, "inspection", on_demand=True)} if cell.board is not None else {}
            self.hands: dict[str, Ros2Hand] = {"hand": Ros2Hand(self, connect_timeout)} if cell.hand is not None else {}
            self.velocity_arms: dict = {}  # the bridge serves no velocity arm: a learned motion runs on `sim` only
            self.human: Ros2Human | None = Ros2Human(self, connect_timeout) if cell.hand is not None else None
            self.programmer = None  # the bridge serves no programming session's bracelets yet
            self.stereo: dict = {}  # nor a stereo pair
            for device in self._devices():
                device.wait_for_server(connect_timeout)
            if self.lockstep:
                self._reset(0 if seed is None else int(seed), faults, connect_timeout)
                self._lockstep(0.0)
            else:
                self.wait_until(lambda: all(t in self._latest for t in self._sensor_topics()), connect_timeout,
                            "no sensor data from the cell")
                self._epoch = self._now
        except BaseException:
            self._shutdown()
            raise
        self.clock = self

    # -- connection ----------------------------------------------------------------
    def _connect(self, timeout: float) -> bool:
        """Wait for a cell: a simulated one (its step service) or a real one (``/clock``); True for the first.

        A simulated cell publishes ``/clock`` too, and under load its clock can be heard before its step service is
        discovered: a cell counts as real only once its clock has been heard for :data:`REAL_CELL_GRACE` with no step
        service, so that a simulated one is not run paced (on its clock, dropping ticks when slow)."""
        end = time.monotonic() + timeout
        heard: float | None = None
        while time.monotonic() < end:
            if self._stepper.service_is_ready():
                return True
            if heard is None and not math.isnan(self._clock_seen):
                heard = time.monotonic()
            if heard is not None and time.monotonic() - heard >= REAL_CELL_GRACE:
                return False
            self.executor.spin_once(timeout_sec=0.05)
        raise BackendError(f"no ROS 2 cell answered within {timeout:g} s: no {rn.STEP_WORLD} service and no {rn.CLOCK} "
                           f"(start one with `tactree serve CELL`; ROS_DOMAIN_ID={os.environ.get('ROS_DOMAIN_ID', '0')})")

    def _bridge_parameters(self, timeout: float) -> dict[str, Any]:
        """What the bridge says of itself: the cell it serves, its physics time step, its gripper speed."""
        client = self.service(GetParameters, f"/{rn.BRIDGE_NODE}/get_parameters", timeout)
        keys = ["cell", "physics_timestep", "gripper_speed"]
        answer = self.call(client, GetParameters.Request(names=keys), self.answer_timeout * 5, "the cell bridge's parameters")
        values = {}
        for key, value in zip(keys, answer.values, strict=True):
            values[key] = value.string_value if value.type == ParameterType.PARAMETER_STRING else value.double_value
        return values

    def _reset(self, seed: int, faults: SimFaults | None, timeout: float) -> None:
        """Rebuild the simulated cell with the run's seed and faults (none: the ones the bridge was started with)."""
        client = self.service(ResetWorld, rn.RESET_WORLD, timeout)
        request = ResetWorld.Request(seed=seed, faults=json.dumps(si_values(faults)) if faults is not None else "")
        answer = self.call(client, request, RESET_TIMEOUT, "the cell's reset")
        if not answer.success:
            raise BackendError(f"the cell could not be reset: {answer.message}")

    # -- waiting -------------------------------------------------------------------
    def wait_until(self, done: Callable[[], bool], timeout: float, what: str) -> None:
        """Spin until ``done()``; after ``timeout`` [s, wall] the world is lost, for ``what`` (at once if it already is)."""
        if self.failure is not None:
            raise WorldLost(self.failure)
        end = time.monotonic() + timeout
        while not done():
            left = end - time.monotonic()
            if left <= 0:
                raise WorldLost(f"{what} for {timeout:g} s")
            self.executor.spin_once(timeout_sec=min(left, 0.05))

    def service(self, srv_type: Any, name: str, timeout: float) -> Any:
        """A client of service ``name``, once the cell serves it (a :class:`BackendError` after ``timeout`` [s])."""
        client = self.node.create_client(srv_type, name)
        if not client.wait_for_service(timeout_sec=timeout):
            raise BackendError(f"the cell serves no {name}")
        return client

    def call(self, client: Any, request: Any, timeout: float, what: str) -> Any:
        future = client.call_async(request)
        self.wait_until(future.done, timeout, f"no answer from {what}")
        return future.result()

    def subscribe(self, msg_type: Any, topic: str, each: Callable[[Any], None] | None = None) -> None:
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

    def received(self, topic: str) -> Any | None:
        """The latest message of ``topic``, or None before the first."""
        return self._latest.get(topic)

    def count(self, topic: str) -> int:
        """How many messages of ``topic`` arrived."""
        return self._counts.get(topic, 0)

    def latest(self, topic: str) -> Any:
        """The latest message of ``topic``; before the first, the world is lost."""
        msg = self.received(topic)
        if msg is None:
            raise WorldLost(f"no message on {topic}")
        return msg

    def _devices(self) -> tuple[Any, ...]:
        """Every device that can be moving: arms, grippers, tools, hands."""
        return (*self.arms.values(), *self.grippers.values(), *self.tools.values(), *self.hands.values())

    def _sensor_topics(self) -> list[str]:
        human = (self.human.topics if self.human is not None else ())
        return [*(t for d in self._devices() for t in d.topics), *human]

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
            self.wait_until(record.sent.done, self.answer_timeout, f"no answer from {record.action}")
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
            self.wait_until(future.done, self.answer_timeout, "no answer to a cancel")
        self._cancels.clear()
        self._goals = [g for g in self._goals if g.handle.accepted]

    def _settle(self, record: _Goal) -> None:
        if record.result is None:
            return
        self.wait_until(record.result.done, self.answer_timeout, f"no result from {record.action}")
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
                self.wait_until(lambda: self._now >= target - 1e-9, self.answer_timeout + dt, f"no {rn.CLOCK}")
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
        self.wait_until(future.done, self.answer_timeout, f"no {rn.CLOCK}")
        answer = future.result()
        stamp = answer.time
        self._now, self.physics_time = answer.run_time, answer.physics_time
        self.wait_until(lambda: all(self._stamped(t, stamp) for t in self._sensor_topics()), self.answer_timeout,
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

    def stop_all(self) -> None:
        """Stop every device and cancel every goal, and wait until the cell has them (unless it is gone)."""
        super().stop_all()
        if self.human is not None:
            self.human.stop()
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


def _ns(stamp: Any) -> int:
    return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)

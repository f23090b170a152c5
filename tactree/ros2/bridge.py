"""``tactree serve``: the MuJoCo cell as a ROS 2 node, speaking what a real cell's drivers speak.

Per arm (names from the cell file's ``ros2`` block, :mod:`tactree.ros2.names`) it publishes the joint states (the
UR joints and the gripper opening), the trajectory controller's state (the setpoints it holds), the TCP pose, the
F/T wrench in the sensor frame, the taxels and the ToF range, and serves a FollowJointTrajectory action (played as a
joint trajectory controller plays it, :meth:`~tactree.sim.arm.SimArm.follow`), a GripperCommand action and the
taping gun's ToolCycle action; halting a goal is cancelling it. The board camera takes a capture on request. A hand
cell (ch. 5-6) is served as its hand (a HandVelocity action, its readings, its description) and the operator's
armband (sEMG chunks, the calibration, the vibration motors). ``/clock`` carries the run time.

The physics advances only through the StepWorld service, in lock-step with the client (or, with ``realtime``, on a
wall-clock timer and with no StepWorld, as a real cell runs): a goal accepted before a step request acts from that
step's first physics step, every sensor is published stamped with the new time before the answer, and the answer
names the goals that ended. Everything runs in one thread, so a run over DDS is the same run as in process.
ResetWorld rebuilds the cell with a seed and faults; the fault draw is a Trigger service.
"""

from __future__ import annotations

import json
import sys
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import rclpy
from control_msgs.action import FollowJointTrajectory, GripperCommand
from control_msgs.msg import JointTrajectoryControllerState
from geometry_msgs.msg import PoseStamped, WrenchStamped
from rclpy.action import ActionServer, CancelResponse, GoalResponse
from rclpy.action.server import ServerGoalHandle
from rclpy.context import Context
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.task import Future
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import JointState, PointCloud2, Range
from std_srvs.srv import Trigger
from tactree_msgs.action import HandVelocity, ToolCycle
from tactree_msgs.msg import EmgChunk, TactileArray
from tactree_msgs.srv import DescribeHand, EmgCalibration, ResetWorld, StepWorld, Vibrate
from unique_identifier_msgs.msg import UUID

from tactree.backend import TAXEL_PITCH, Command, CommandStatus
from tactree.cell import Cell
from tactree.errors import BackendError
from tactree.faults import SimFaults
from tactree.ros2 import names as rn
from tactree.ros2.messages import (
    controller_state,
    header,
    joint_state,
    point_cloud,
    pose_stamped,
    proximity_range,
    seconds,
    tactile_array,
    to_time,
    wrench_stamped,
)
from tactree.sim.backend import SimBackend
from tactree.sim.fault_sample import FaultSample
from tactree.sim.finger_sensors import TOF_RANGE
from tactree.sim.hand_backend import HandBackend

__all__ = ["CellBridge", "serve"]


RESULT_TIMEOUT = 2
"""How long [s, wall] a server keeps an ended goal (rclpy's default is 900 s): a client asks for each result when its goal
is accepted, and a hand's velocity goals come one a tick, which the servers' status messages would otherwise pile up."""


@dataclass
class _Goal:
    """A goal being executed: the simulated command behind it, and how its result message is made."""

    uuid: bytes
    command: Command
    result: Callable[[Command], Any]
    ended: Future = field(default_factory=Future)


class CellBridge:
    """One simulated cell served on ROS 2; see the module docstring."""

    def __init__(self, cell: Cell, faults: SimFaults | None = None, seed: int = 0, context: Context | None = None,
                 realtime: float | None = None) -> None:
        self.cell = cell
        self.context = context or Context()
        if not self.context.ok():
            rclpy.init(context=self.context)
        self.node = rclpy.create_node(rn.BRIDGE_NODE, context=self.context)
        self._faults = faults
        self.sim = self._build(faults, seed)
        self.names = rn.all_arm_names(cell)
        self._goals: dict[bytes, _Goal] = {}
        self._hand_command: Command | None = None
        node = self.node
        node.declare_parameter("cell", cell.name)
        node.declare_parameter("physics_timestep", self._timestep())
        node.declare_parameter("gripper_speed", 0.05)
        self._clock = node.create_publisher(Clock, rn.CLOCK, 10)
        self._pubs: dict[str, dict[str, Any]] = {}
        self._hand_pubs: dict[str, Any] = {}
        self._servers: list[ActionServer] = []
        if cell.hand is not None:
            self._serve_hand()
        for arm, n in self.names.items():
            pubs = {"joints": node.create_publisher(JointState, n.joint_states, 10),
                    "wrench": node.create_publisher(WrenchStamped, n.wrench, 10),
                    "state": node.create_publisher(JointTrajectoryControllerState, n.controller_state, 10),
                    "pose": node.create_publisher(PoseStamped, n.tcp_pose, 10)}
            self._serve(FollowJointTrajectory, n.trajectory, lambda goal, a=arm: self._trajectory(a, goal), _hold)
            if arm in self.sim.grippers:
                pubs["tactile"] = node.create_publisher(TactileArray, n.tactile, 10)
                pubs["tof"] = node.create_publisher(Range, n.proximity, 10)
                self._serve(GripperCommand, n.gripper, lambda goal, a=arm: self._gripper(a, goal), lambda gh, a=arm: self.sim.grippers[a].stop())
            if self.sim.scene.arms[arm].gun is not None:
                self._serve(ToolCycle, n.tool, self._tool, lambda gh: self.sim.tools["taping_gun"].stop())
            self._pubs[arm] = pubs
        self._points = {cam: node.create_publisher(PointCloud2, rn.camera_points(cam), 2) for cam in self.sim.cameras}
        for cam in self.sim.cameras:
            node.create_service(Trigger, rn.camera_capture(cam), lambda req, resp, c=cam: self._capture(c, resp))
        if realtime is None:
            node.create_service(StepWorld, rn.STEP_WORLD, self._step)
        else:  # a cell that runs on its own clock, as a real one does: no lock-step
            node.create_timer(realtime, lambda: self._advance(realtime))
        node.create_service(ResetWorld, rn.RESET_WORLD, self._reset)
        node.create_service(Trigger, rn.FAULT_DRAW, self._fault_draw)
        self.executor = SingleThreadedExecutor(context=self.context)
        self.executor.add_node(node)

    def _build(self, faults: SimFaults | None, seed: int) -> Any:
        """The cell (a harness cell, or a hand cell with its operator), with its cameras' renderers made (the first
        capture makes its GL context, which takes a while), so that a capture answers within the client's answer
        timeout."""
        if self.cell.hand is not None:
            return HandBackend(self.cell, seed)
        sim = SimBackend(self.cell, faults, seed)
        for camera in sim.cameras.values():
            camera.point_cloud()
        return sim

    def _timestep(self) -> float:
        """The physics time step [s] (a hand cell's physics steps once per tick: 0)."""
        return float(self.sim.model.opt.timestep) if isinstance(self.sim, SimBackend) else 0.0

    def _physics_time(self) -> float:
        return float(self.sim.data.time) if isinstance(self.sim, SimBackend) else float(self.sim.clock.t)

    def _serve_hand(self) -> None:
        """A hand cell: the hand's tactile readings and velocity action, its description, and the operator's armband
        (the sEMG stream, the cued calibration, the vibration motors)."""
        node = self.node
        self._hand_pubs = {"tactile": node.create_publisher(TactileArray, rn.HAND_TACTILE, 10),
                           "emg": node.create_publisher(EmgChunk, rn.HUMAN_EMG, 10)}
        self._serve(HandVelocity, rn.HAND_VELOCITY, self._hand_velocity, lambda gh: self.sim.hands["hand"].stop())
        node.create_service(DescribeHand, rn.HAND_DESCRIBE, self._describe_hand)
        node.create_service(EmgCalibration, rn.HUMAN_CALIBRATION, self._calibration)
        node.create_service(Vibrate, rn.HUMAN_VIBRATE, self._vibrate)

    def _hand_velocity(self, goal: Any) -> Command | str:
        """A velocity goal runs until cancelled (the hand then holds) or replaced by the next goal (which ends it)."""
        try:
            self.sim.hands["hand"].set_velocity(np.asarray(goal.velocity, dtype=float))
        except BackendError as exc:
            return str(exc)
        previous = self._hand_command
        if previous is not None and not previous.done:
            previous.status, previous.reason = CommandStatus.FAILED, "replaced by the next velocity"
        self._hand_command = Command("hand", "velocity")
        return self._hand_command

    def _describe_hand(self, request: Any, response: Any) -> Any:
        hand = self.sim.hands["hand"]
        response.fingers, response.features = list(hand.fingers), int(hand.features)
        response.synergy = [float(v) for v in hand.synergy]
        response.joint_fingers = [int(v) for v in hand.joint_fingers]
        response.pad_normals = [] if hand.pad_normals is None else [float(v) for v in np.ravel(hand.pad_normals)]
        response.taxel_pitch = float("nan") if hand.taxel_pitch is None else float(hand.taxel_pitch)
        return response

    def _calibration(self, request: Any, response: Any) -> Any:
        raw, cues = self.sim.human.calibration()
        response.channels, response.samples, response.cues = int(raw.shape[1]), [float(v) for v in raw.ravel()], [str(c) for c in cues]
        return response

    def _vibrate(self, request: Any, response: Any) -> Any:
        try:
            self.sim.human.vibrate(request.pattern, request.intensity)
        except BackendError as exc:
            response.success, response.message = False, str(exc)
            return response
        response.success, response.message = True, ""
        return response

    # -- actions ---------------------------------------------------------------------
    def _serve(self, action: Any, name: str, start: Callable[[Any], Command | str], cancel: Callable[[ServerGoalHandle], None]) -> None:
        """An action server whose goals start a simulated command at once (before the goal's answer reaches the client,
        so the next step request finds it running) and end when the command ends."""

        def accepted(gh: ServerGoalHandle) -> None:
            started = start(gh.request)
            if isinstance(started, str):  # an invalid goal: aborted with the reason at the next step
                started = Command("bridge", "invalid", CommandStatus.FAILED, started)
            self._goals[bytes(gh.goal_id.uuid)] = _Goal(bytes(gh.goal_id.uuid), started, _results[action])
            gh.execute()

        async def execute(gh: ServerGoalHandle) -> Any:
            goal = self._goals[bytes(gh.goal_id.uuid)]
            await goal.ended
            self._goals.pop(goal.uuid, None)
            cmd = goal.command
            if cmd.status is CommandStatus.SUCCEEDED:
                gh.succeed()
            elif gh.is_cancel_requested:
                gh.canceled()
            else:
                gh.abort()
            return goal.result(cmd)

        def on_cancel(gh: ServerGoalHandle) -> CancelResponse:
            goal = self._goals.get(bytes(gh.goal_id.uuid))
            if goal is not None and not goal.command.done:
                cancel(gh)
                goal.command.cancel()
            return CancelResponse.ACCEPT

        self._servers.append(ActionServer(self.node, action, name, execute_callback=execute, goal_callback=lambda req: GoalResponse.ACCEPT,
                                          handle_accepted_callback=accepted, cancel_callback=on_cancel, result_timeout=RESULT_TIMEOUT))

    def _trajectory(self, arm: str, goal: Any) -> Command | str:
        """Play a FollowJointTrajectory goal on ``arm``: its joints in any order, points from the goal's start (a first
        point later than 0 s is reached from the current setpoint)."""
        traj = goal.trajectory
        joints = self.names[arm].joints
        if sorted(traj.joint_names) != sorted(joints):
            return f"{arm}: the trajectory's joints {list(traj.joint_names)} are not the arm's {list(joints)}"
        if not traj.points:
            return f"{arm}: the trajectory has no points"
        order = [list(traj.joint_names).index(j) for j in joints]
        times = np.array([seconds(p.time_from_start) for p in traj.points])
        q = np.array([[p.positions[k] for k in order] for p in traj.points])
        if np.any(np.diff(times) < 0):
            return f"{arm}: the trajectory's times go backwards"
        sim_arm = self.sim.arms[arm]
        if times[0] > 0:
            times, q = np.concatenate([[0.0], times]), np.vstack([sim_arm.setpoint, q])
        return sim_arm.follow(times, q)

    def _gripper(self, arm: str, goal: Any) -> Command:
        speed = float(self.node.get_parameter("gripper_speed").value)
        return self.sim.grippers[arm].move(goal.command.position, speed, goal.command.max_effort)

    def _tool(self, goal: Any) -> Command:
        return self.sim.tools["taping_gun"].trigger(goal.frame)

    # -- services ----------------------------------------------------------------------
    def _advance(self, dt: float) -> list[_Goal]:
        """Advance the physics by ``dt`` (0: not at all), end the goals whose commands ended, publish every sensor at
        the new time; the goals that ended."""
        if dt > 0:
            self.sim.step(dt)
        ended = [g for g in self._goals.values() if g.command.done and not g.ended.done()]
        for goal in ended:
            goal.ended.set_result(True)
        self.publish(self.sim.clock.now())
        return ended

    def _step(self, request: Any, response: Any) -> Any:
        """StepWorld: :meth:`_advance` by the requested duration, and answer with the new time and the goals that ended."""
        ended = self._advance(seconds(request.duration))
        t = self.sim.clock.now()
        response.time = to_time(t)
        response.run_time, response.physics_time = float(t), self._physics_time()
        response.ended_goals = [UUID(uuid=list(g.uuid)) for g in ended]
        response.failure = getattr(self.sim, "failure", None) or ""  # a hand cell cannot diverge that way
        return response

    def _reset(self, request: Any, response: Any) -> Any:
        """Rebuild the cell with ``seed`` and ``faults`` (the sim faults as JSON, quantities with their units,
        :func:`~tactree.units.si_values`; empty: the ones it was started with)."""
        try:
            faults = SimFaults.model_validate(json.loads(request.faults)) if request.faults else self._faults
        except ValueError as exc:
            response.success, response.message = False, f"invalid faults: {exc}"
            return response
        for goal in list(self._goals.values()):
            goal.command.cancel()
            if not goal.ended.done():
                goal.ended.set_result(True)
        self.sim.close()
        self.sim = self._build(faults, int(request.seed))
        self._hand_command = None
        response.success, response.message = True, f"cell `{self.cell.name}` rebuilt with seed {request.seed}"
        return response

    def _fault_draw(self, request: Any, response: Any) -> Any:
        sample = getattr(self.sim, "sample", None)  # a hand cell draws no faults
        response.success, response.message = True, json.dumps(fault_draw_json(sample) if sample is not None else {})
        return response

    def _capture(self, camera: str, response: Any) -> Any:
        t = self.sim.clock.now()
        self._points[camera].publish(point_cloud(t, self.sim.cameras[camera].point_cloud()))
        response.success, response.message = True, f"captured at {t:.3f} s"
        return response

    # -- sensors -----------------------------------------------------------------------
    def publish(self, t: float) -> None:
        """Every sensor of the cell and the clock, stamped ``t`` (run time)."""
        if self._hand_pubs:
            hand = self.sim.hands["hand"]
            self._hand_pubs["tactile"].publish(tactile_array(t, "hand", hand.tactile(), hand.taxel_pitch or float("nan")))
            emg = self.sim.human.emg()
            self._hand_pubs["emg"].publish(EmgChunk(header=header(t, "armband"), channels=int(emg.shape[1]),
                                                       samples=[float(v) for v in emg.ravel()]))
        for arm, n in self.names.items():
            pubs, sim_arm = self._pubs[arm], self.sim.arms[arm]
            gripper = self.sim.grippers.get(arm)
            width = [gripper.width()] if gripper is not None else []
            pubs["joints"].publish(joint_state(t, [*n.joints, *([n.gripper_joint] if width else [])], [*sim_arm.joints(), *width]))
            pubs["state"].publish(controller_state(t, n.joints, sim_arm.setpoint, sim_arm.joints()))
            pubs["pose"].publish(pose_stamped(t, sim_arm.pose()))
            w = sim_arm.wrench()
            rot = sim_arm.ik.fk(sim_arm.joints())[1]
            pubs["wrench"].publish(wrench_stamped(t, n.frame, rot.T @ np.asarray(w.force), rot.T @ np.asarray(w.torque)))
            if gripper is not None:
                pubs["tactile"].publish(tactile_array(t, f"{n.frame}_pad", gripper.tactile(), TAXEL_PITCH))
                pubs["tof"].publish(proximity_range(t, f"{n.frame}_tof", gripper.proximity(), TOF_RANGE))
        self._clock.publish(Clock(clock=to_time(t)))

    def spin(self) -> None:
        """Serve until shut down (Ctrl-C or the context shut down)."""
        try:
            self.executor.spin()
        except (KeyboardInterrupt, ExternalShutdownException):
            pass

    def close(self) -> None:
        self.sim.close()
        for server in self._servers:
            server.destroy()
        self.executor.shutdown(timeout_sec=1.0)
        self.node.destroy_node()
        if self.context.ok():
            rclpy.shutdown(context=self.context)


def _hold(gh: ServerGoalHandle) -> None:
    """A cancelled trajectory holds its last setpoint, as the in-process arm does when its command is cancelled (a
    real joint trajectory controller holds the measured position; ``Arm.stop`` sends that as a one-point goal)."""


def _trajectory_result(cmd: Command) -> Any:
    code = FollowJointTrajectory.Result.SUCCESSFUL if cmd.status is CommandStatus.SUCCEEDED else FollowJointTrajectory.Result.INVALID_GOAL
    if cmd.kind != "invalid" and cmd.status is not CommandStatus.SUCCEEDED:
        code = FollowJointTrajectory.Result.PATH_TOLERANCE_VIOLATED
    return FollowJointTrajectory.Result(error_code=code, error_string=cmd.reason or cmd.status.value)


def _gripper_result(cmd: Command) -> Any:
    stalled = "stalled_at" in cmd.details
    width = float(cmd.details.get("stalled_at", cmd.details.get("width", 0.0)))  # type: ignore[arg-type]
    return GripperCommand.Result(position=width, effort=float(cmd.details.get("max_force", 0.0)) if stalled else 0.0,  # type: ignore[arg-type]
                                 stalled=stalled, reached_goal=cmd.status is CommandStatus.SUCCEEDED and not stalled)


def _tool_result(cmd: Command) -> Any:
    return ToolCycle.Result(success=cmd.status is CommandStatus.SUCCEEDED, message=cmd.reason or cmd.status.value)


def _hand_result(cmd: Command) -> Any:
    return HandVelocity.Result(held=cmd.status is CommandStatus.CANCELLED)


_results: dict[Any, Callable[[Command], Any]] = {FollowJointTrajectory: _trajectory_result, GripperCommand: _gripper_result, ToolCycle: _tool_result,
                                                 HandVelocity: _hand_result}


def fault_draw_json(sample: FaultSample) -> dict[str, Any]:
    """A fault draw as JSON: per body its board-plane offset [m] and yaw [rad], per branch its wire stiffness and
    friction multipliers, the dead taxels and each arm's F/T bias [N]."""
    return {
        "offsets": {k: {"xy": [float(v) for v in xy], "yaw": float(yaw)} for k, (xy, yaw) in sample.offsets.items()},
        "wire_stiffness": {k: float(v) for k, v in sample.wire_stiffness.items()},
        "wire_friction": {k: float(v) for k, v in sample.wire_friction.items()},
        "dead_taxels": [int(i) for i in sample.dead_taxels],
        "ft_bias": {k: [float(x) for x in v] for k, v in sample.ft_bias.items()},
    }


def serve(cell: Cell, faults: SimFaults | None, seed: int, realtime: float | None = None) -> None:
    """Run the bridge until interrupted, printing :data:`~tactree.ros2.names.READY` once it serves; with ``realtime``
    [s] it steps by that much on a wall-clock timer instead of in lock-step."""
    bridge = CellBridge(cell, faults, seed, realtime=realtime)
    bridge.publish(bridge.sim.clock.now())
    print(f"{rn.READY}: cell `{cell.name}`, seed {seed}, {len(bridge.names)} arm(s)", flush=True)
    try:
        bridge.spin()
    finally:
        bridge.close()
        sys.stdout.flush()


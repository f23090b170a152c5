"""The ROS 2 names of a cell: each arm's driver topics and actions (from the cell file's ``ros2`` block), the cell's
camera, clock and lock-step services. Pure data: both the backend and the bridge read them, without rclpy."""

from __future__ import annotations

from dataclasses import dataclass

from tactree.cell import ArmMount, Cell

__all__ = ["ArmNames", "arm_names", "UR_JOINTS", "CLOCK", "STEP_WORLD", "RESET_WORLD", "FAULT_DRAW", "BRIDGE_NODE", "READY", "HAND_TACTILE", "HAND_VELOCITY",
           "HAND_DESCRIBE", "HUMAN_EMG", "HUMAN_CALIBRATION", "HUMAN_VIBRATE",
           "camera_capture", "camera_points", "GRIPPER_JOINT", "all_arm_names"]

UR_JOINTS = ("shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint", "wrist_2_joint", "wrist_3_joint")
"""A UR arm's joints, base to flange, as ``ur_robot_driver`` names them (after its ``tf_prefix``)."""
GRIPPER_JOINT = "gripper_width"
"""The gripper's joint in the arm's joint states: the opening between the fingers [m]."""
CLOCK = "/clock"
STEP_WORLD = "/tactree/step_world"
"""``tactree_msgs/srv/StepWorld``: the lock-step of a simulated cell; a real cell has none and runs on its clock."""
RESET_WORLD = "/tactree/reset_world"
"""``tactree_msgs/srv/ResetWorld``: rebuild the simulated cell with a seed and faults."""
FAULT_DRAW = "/tactree/fault_draw"
"""``std_srvs/srv/Trigger``: the simulated cell's current fault draw, as JSON in the answer's message."""
READY = "tactree serve: ready"
"""The line ``tactree serve`` prints (and flushes) once every topic, service and action is up."""
HAND_TACTILE = "/hand/tactile"
"""``tactree_msgs/TactileArray`` of a hand cell: one row per sensorized finger, one column per channel."""
HAND_VELOCITY = "/hand/velocity"
"""``tactree_msgs/action/HandVelocity``: the hand's joints at a velocity until cancelled (then it holds) or replaced."""
HAND_DESCRIBE = "/hand/describe"
"""``tactree_msgs/srv/DescribeHand``: the hand's fingers, channels, synergy, joint-to-finger map, normals, pitch."""
HUMAN_EMG = "/human/emg"
"""``tactree_msgs/EmgChunk``: the operator's armband, the samples of each step."""
HUMAN_CALIBRATION = "/human/calibration"
"""``tactree_msgs/srv/EmgCalibration``: a cued open/close calibration recording."""
HUMAN_VIBRATE = "/human/vibrate"
"""``tactree_msgs/srv/Vibrate``: set a vibration motor's duty."""
BRIDGE_NODE = "tactree_cell"
"""The node name of ``tactree serve``; its parameters say which cell it serves and its physics time step."""


def camera_capture(name: str) -> str:
    """``std_srvs/srv/Trigger`` that takes one capture of camera ``name`` (as a structured-light camera's driver does)."""
    return f"/{name}/capture"


def camera_points(name: str) -> str:
    """``sensor_msgs/PointCloud2`` of camera ``name``'s captures, in the world frame."""
    return f"/{name}/points"


@dataclass(frozen=True)
class ArmNames:
    """The resolved ROS 2 names of one arm, its gripper and tool."""

    joints: tuple[str, ...]
    gripper_joint: str
    joint_states: str
    wrench: str
    tcp_pose: str
    trajectory: str
    controller_state: str
    gripper: str
    tactile: str
    proximity: str
    tool: str
    frame: str
    """The F/T sensor's frame, which the wrench is expressed in."""


def _resolve(namespace: str, name: str) -> str:
    return name if name.startswith("/") else f"/{namespace.strip('/')}/{name}"


def arm_names(name: str, mount: ArmMount) -> ArmNames:
    """The names of arm ``name`` from its cell entry's ``ros2`` block."""
    r = mount.ros2
    ns = r.namespace if r.namespace is not None else name
    prefix = r.joint_prefix if r.joint_prefix is not None else f"{name}_"
    return ArmNames(
        joints=tuple(prefix + j for j in UR_JOINTS),
        gripper_joint=prefix + GRIPPER_JOINT,
        joint_states=_resolve(ns, r.joint_states),
        wrench=_resolve(ns, r.wrench),
        tcp_pose=_resolve(ns, r.tcp_pose),
        trajectory=_resolve(ns, r.trajectory_action),
        controller_state=_resolve(ns, r.controller_state),
        gripper=_resolve(ns, r.gripper_action),
        tactile=_resolve(ns, r.tactile),
        proximity=_resolve(ns, r.proximity),
        tool=_resolve(ns, r.tool_action),
        frame=f"{prefix}tool0",
    )


def all_arm_names(cell: Cell) -> dict[str, ArmNames]:
    """Every arm's names."""
    return {name: arm_names(name, mount) for name, mount in cell.arms.items()}

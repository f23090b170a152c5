"""Conversions between tactree's values and ROS 2 messages: times, joint states, wrenches, taxels, ranges, clouds.

Times are run time [s] carried as integer nanoseconds (``builtin_interfaces/Time``): a stamp converts back to within
half a nanosecond.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from builtin_interfaces.msg import Duration, Time
from control_msgs.msg import JointTrajectoryControllerState
from geometry_msgs.msg import PoseStamped, WrenchStamped
from sensor_msgs.msg import JointState, PointCloud2, PointField, Range
from std_msgs.msg import Header
from tactree_msgs.msg import TactileArray

from tactree.geometry import Pose
from tactree.sim.spatial import matrix_rpy, quat_from_rpy

__all__ = ["to_time", "to_duration", "seconds", "header", "joint_state", "controller_state", "pose_stamped", "pose_of", "wrench_stamped", "tactile_array", "tactile_values", "proximity_range",
           "point_cloud", "cloud_points", "range_value"]


def _split(t: float) -> tuple[int, int]:
    ns = int(round(t * 1e9))
    return ns // 1_000_000_000, ns % 1_000_000_000


def to_time(t: float) -> Time:
    sec, nanosec = _split(t)
    return Time(sec=sec, nanosec=nanosec)


def to_duration(t: float) -> Duration:
    sec, nanosec = _split(t)
    return Duration(sec=sec, nanosec=nanosec)


def seconds(stamp: Time | Duration) -> float:
    """A ``Time`` or ``Duration`` in seconds."""
    return stamp.sec + stamp.nanosec * 1e-9


def header(t: float, frame: str) -> Header:
    return Header(stamp=to_time(t), frame_id=frame)


def joint_state(t: float, names: Sequence[str], positions: Sequence[float]) -> JointState:
    return JointState(header=header(t, ""), name=list(names), position=[float(v) for v in positions])


def controller_state(t: float, names: Sequence[str], reference: Sequence[float], feedback: Sequence[float]) -> JointTrajectoryControllerState:
    """A joint trajectory controller's state: the setpoints it holds (``reference``) and the measured joints."""
    msg = JointTrajectoryControllerState(header=header(t, ""), joint_names=list(names))
    msg.reference.positions = [float(v) for v in reference]
    msg.feedback.positions = [float(v) for v in feedback]
    msg.error.positions = [float(r - f) for r, f in zip(reference, feedback, strict=True)]
    return msg


def pose_stamped(t: float, pose: Pose) -> PoseStamped:
    """A TCP pose in the world frame; the orientation is the pose's roll-pitch-yaw as a quaternion."""
    msg = PoseStamped(header=header(t, "world"))
    msg.pose.position.x, msg.pose.position.y, msg.pose.position.z = (float(v) for v in pose.p_world)
    w, x, y, z = quat_from_rpy(pose.rpy_world)
    msg.pose.orientation.w, msg.pose.orientation.x, msg.pose.orientation.y, msg.pose.orientation.z = float(w), float(x), float(y), float(z)
    return msg


def pose_of(msg: PoseStamped) -> Pose:
    """The :class:`~tactree.geometry.Pose` of a :func:`pose_stamped` message."""
    o, p = msg.pose.orientation, msg.pose.position
    w, x, y, z = o.w, o.x, o.y, o.z
    rot = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                    [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                    [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    return Pose((float(p.x), float(p.y), float(p.z)), matrix_rpy(rot))


def wrench_stamped(t: float, frame: str, force: Sequence[float], torque: Sequence[float]) -> WrenchStamped:
    msg = WrenchStamped(header=header(t, frame))
    msg.wrench.force.x, msg.wrench.force.y, msg.wrench.force.z = (float(v) for v in force)
    msg.wrench.torque.x, msg.wrench.torque.y, msg.wrench.torque.z = (float(v) for v in torque)
    return msg


def tactile_array(t: float, frame: str, voltages: np.ndarray, pitch: float) -> TactileArray:
    """A taxel frame; the contact indicator is the guards' to compute, so it goes as NaN."""
    rows, cols = voltages.shape
    return TactileArray(header=header(t, frame), rows=rows, cols=cols, pitch=float(pitch),
                        voltages=[float(v) for v in voltages.ravel()], indicator=float("nan"))


def tactile_values(msg: TactileArray) -> np.ndarray:
    """The readings of a :func:`tactile_array` message, shape (rows, cols)."""
    return np.asarray(msg.voltages, dtype=float).reshape(msg.rows, msg.cols)


def proximity_range(t: float, frame: str, distance: float | None, max_range: float) -> Range:
    """A ToF reading (the simulated sensor is one ray: no field of view); nothing in range is +inf (REP 117)."""
    return Range(header=header(t, frame), radiation_type=Range.INFRARED, field_of_view=0.0, min_range=0.0,
                 max_range=float(max_range), range=float("inf") if distance is None else float(distance))


def range_value(msg: Range) -> float | None:
    """A ToF reading as :meth:`~tactree.backend.Gripper.proximity` gives it."""
    return None if not np.isfinite(msg.range) else float(msg.range)


def point_cloud(t: float, points: np.ndarray) -> PointCloud2:
    """An unorganised cloud of float32 x, y, z in the world frame."""
    pts = np.ascontiguousarray(points, dtype=np.float32).reshape(-1, 3)
    fields = [PointField(name=n, offset=4 * k, datatype=PointField.FLOAT32, count=1) for k, n in enumerate("xyz")]
    return PointCloud2(header=header(t, "world"), height=1, width=len(pts), fields=fields, is_bigendian=False, point_step=12,
                       row_step=12 * len(pts), data=pts.tobytes(), is_dense=True)


def cloud_points(msg: PointCloud2) -> np.ndarray:
    """The (N, 3) points of a cloud written by :func:`point_cloud`."""
    return np.frombuffer(bytes(msg.data), dtype=np.float32).reshape(-1, 3).astype(float)

"""tactree on ROS 2 (Jazzy, rclpy): the ``ros2`` backend and ``tactree serve``, the simulated cell as ROS 2 nodes.

Only this package imports rclpy, and only when a ROS 2 run or the bridge starts. The backend speaks the interfaces
of a real cell (``control_msgs`` FollowJointTrajectory and GripperCommand, ``sensor_msgs/JointState``,
``geometry_msgs/WrenchStamped``, ``sensor_msgs/Range``, ``/clock``); the bridge serves them from the MuJoCo cell,
plus a lock-step service that makes a run over DDS step for step the run in process.
"""

from __future__ import annotations

import os

from tactree.errors import BackendError

__all__ = ["missing_ros2"]

os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
"""DDS discovery stays on this machine unless the user says otherwise (``SUBNET`` to reach a real cell's drivers)."""


def missing_ros2(what: str, exc: ImportError) -> BackendError:
    """The error for ``what`` (the backend, the bridge) when ROS 2 or the built interfaces cannot be imported."""
    return BackendError(f"{what} needs ROS 2 Jazzy ({exc.name or exc}): install the `ros2` extra (`pip install 'tactree[ros2]'`) "
                        "and build the interfaces (`bash scripts/ros2_interfaces.sh`)")

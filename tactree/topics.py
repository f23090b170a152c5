"""Topic names of the backend's sensor streams and of the estimates skills report, one place for every layer.

Guards name the signals they watch by these topics (``/left/wrench`` → the signal ``/left/wrench.force.norm``),
the run log writes its messages under them, and the viewer and blame read them back.
"""

from __future__ import annotations

__all__ = ["crop_topic", "wrench_topic", "pose_topic", "finger_topic", "tactile_topic", "proximity_topic", "fingertip_topic", "grasp_topic",
           "phase_topic", "cloud_topic", "PROGRAMMING_TOPIC"]

PROGRAMMING_TOPIC = "/programmer/session"
"""A programming session's state each tick (``tactree_msgs/ProgrammingTick``), reported by its states (thesis ch. 4)."""


def wrench_topic(arm: str) -> str:
    return f"/{arm}/wrench"


def pose_topic(arm: str) -> str:
    return f"/{arm}/tcp_pose"


def finger_topic(gripper: str) -> str:
    return f"/{gripper}/gripper/joint_states"


def tactile_topic(gripper: str) -> str:
    return f"/{gripper}/gripper/tactile"


def proximity_topic(gripper: str) -> str:
    return f"/{gripper}/gripper/proximity"


def fingertip_topic(hand: str, finger: str) -> str:
    """A hand's sensorized finger: its 3-axis force (WrenchStamped, sensor frame) or its taxel pad (TactileArray)."""
    return f"/{hand}/{finger}/tip"


def grasp_topic(hand: str) -> str:
    """A shared-autonomy grasp's loop state (``tactree_msgs/GraspLoop``), reported by the skill."""
    return f"/{hand}/grasp"


def phase_topic(hand: str, finger: str) -> str:
    """The phase posterior of one finger's HMM (``tactree_msgs/HmmPosterior``), reported by the skill."""
    return f"/{hand}/{finger}/phase"


def cloud_topic(camera: str) -> str:
    return f"/{camera}/points"


def crop_topic(camera: str) -> str:
    """Where the run log keeps the crops an inspection guard judged from ``camera``'s captures."""
    return f"/{camera}/crop"

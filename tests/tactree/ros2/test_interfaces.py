"""The interfaces ros2/ builds: control_msgs' types hash as the published package's do, so goals reach a real
ur_robot_driver and gripper driver; tactree_msgs carries the lock-step and tool interfaces."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import pytest

SHARE = Path(sys.prefix) / "share"

PUBLISHED = {
    # RIHS01 hashes from the generated C of a control_msgs (ROS 2 Jazzy, 5.x) build, the `*__description.c` files
    # of github.com/saahu27/aprs (aprs_ws/build/control_msgs/rosidl_generator_c/...).
    ("action", "FollowJointTrajectory"): "738ebcb7a2d7cfa42f9f1001cc99ce3a4383d1cfe508015d9be8485e4b1c66f6",
    ("action", "GripperCommand"): "e17c0e644eccf14bea84a0a93e0977182872c2eb7873ca6694900059b46dbc84",
    ("msg", "GripperCommand"): "57eb8f326c9889ca8bb34ead82cc94cc09bf6bc5c3b6c09546dca3a00b589890",
}


def _hash(package: str, kind: str, name: str) -> str:
    description = json.loads((SHARE / package / kind / f"{name}.json").read_text(encoding="utf-8"))
    own = [h for h in description["type_hashes"] if h["type_name"] == f"{package}/{kind}/{name}"]
    return own[0]["hash_string"]


@pytest.mark.parametrize(("kind", "name"), sorted(PUBLISHED))
def test_control_msgs_types_hash_as_the_published_package(kind: str, name: str) -> None:
    assert _hash("control_msgs", kind, name) == f"RIHS01_{PUBLISHED[(kind, name)]}"


def test_the_python_types_of_both_packages_import() -> None:
    from control_msgs.action import FollowJointTrajectory, GripperCommand
    from control_msgs.msg import JointTrajectoryControllerState
    from tactree_msgs.action import ToolCycle
    from tactree_msgs.msg import TactileArray
    from tactree_msgs.srv import ResetWorld, StepWorld

    goal = FollowJointTrajectory.Goal()
    assert hasattr(goal, "goal_time_tolerance") and hasattr(GripperCommand.Goal().command, "max_effort")
    assert hasattr(JointTrajectoryControllerState(), "reference") and hasattr(ToolCycle.Goal(), "frame")
    assert hasattr(StepWorld.Response(), "ended_goals") and hasattr(ResetWorld.Request(), "faults")
    assert isinstance(TactileArray(voltages=[0.5]).voltages[0], float)

"""Building a backend by name: without ROS 2 installed, ``ros2`` says which extra to install."""

from __future__ import annotations

import sys

import pytest

from tactree.api import load
from tactree.backend_factory import create_backend
from tactree.errors import BackendError
from tests.conftest import TASK_SPECS


def test_ros2_without_its_extra_names_the_extra_and_the_interface_build(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "tactree.ros2.backend", None)  # as if rclpy or the interfaces were missing
    with pytest.raises(BackendError) as err:
        create_backend("ros2", load(TASK_SPECS / "place_lu11.yaml"))
    message = str(err.value)
    assert "backend `ros2` needs ROS 2 Jazzy" in message
    assert "pip install 'tactree[ros2]'" in message and "scripts/ros2_interfaces.sh" in message

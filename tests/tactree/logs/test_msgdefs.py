"""The shipped ROS 2 package's .msg files are the run log's definitions; every schema parses."""

from __future__ import annotations

import json
import re

import pytest
from mcap_ros2._dynamic import generate_dynamic

from tactree.logs.msgdefs import JSON_TOPICS, ROS2_TYPES, json_schema, ros2_schema
from tests.conftest import REPO

PACKAGE = REPO / "ros2" / "tactree_msgs"


@pytest.mark.parametrize("datatype", ROS2_TYPES)
def test_every_schema_parses_with_its_dependencies(datatype: str) -> None:
    decoders = generate_dynamic(datatype, ros2_schema(datatype))
    assert datatype in decoders


BRIDGE_ONLY = {"EmgChunk"}
"""Messages of the package that only ``tactree serve`` and the ros2 backend exchange (an armband's sEMG chunks); the run
log does not carry them."""


def test_the_msg_package_holds_exactly_our_own_types_as_defined() -> None:
    ours = {t.split("/")[1] for t in ROS2_TYPES if t.startswith("tactree_msgs/")}
    files = {p.stem: p.read_text() for p in (PACKAGE / "msg").glob("*.msg")}
    assert set(files) == ours | BRIDGE_ONLY and not ours & BRIDGE_ONLY
    for name, text in files.items():
        if name in BRIDGE_ONLY:
            continue
        definition = ros2_schema(f"tactree_msgs/{name}").split("=" * 80)[0]
        assert text.strip() == definition.strip()
    cmake = (PACKAGE / "CMakeLists.txt").read_text()
    assert set(re.findall(r'"msg/(\w+)\.msg"', cmake)) == ours | BRIDGE_ONLY
    assert "<name>tactree_msgs</name>" in (PACKAGE / "package.xml").read_text()


@pytest.mark.parametrize("topic", sorted(JSON_TOPICS))
def test_json_schemas_are_json(topic: str) -> None:
    name, data = json_schema(topic)
    assert name.startswith("tactree.") and json.loads(data)["type"] == "object"

"""Aiming the insertion by what the stereo pair sees of the held housing (thesis §4.2.2)."""

from __future__ import annotations

import numpy as np
import pytest

import tactree
from tactree.geometry import Pose
from tactree.skills.connector_vision import world_offset


@pytest.mark.parametrize(("rpy", "offset", "world"), [
    ((0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (1.0, 0.0, 0.0)),  # along the fingers' width: along the world's x
    ((0.0, 0.0, 0.0), (0.0, 0.0, 1.0), (0.0, 0.0, -1.0)),  # further out of the tool: lower, the tool pointing down
    ((0.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, -1.0, 0.0)),  # the closing direction is the pose frame's −y
    ((0.0, 0.0, np.pi / 2), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0)),  # the tool turned a quarter about the vertical
])
def test_a_tool_frame_offset_in_world_axes(rpy, offset, world) -> None:
    assert world_offset(np.array(offset), Pose((0.0, 0.0, 0.0), rpy)) == pytest.approx(np.array(world), abs=1e-12)


def test_vision_on_a_cell_without_a_stereo_pair_fails_naming_the_node(write_spec) -> None:
    spec = tactree.load(write_spec("""
        tactree: 1
        name: no-pair
        cell: harness_3branch
        tree:
          sequence:
            - {skill: place_connector, connector: LU10, vision: true, name: Place}
    """))
    result = tactree.run(spec, backend="dryrun", seed=0, max_time=20)  # the tree's logic: no pair to look with
    assert result.status == "FAILURE" and result.failure is not None and result.failure.node == "Place"
    assert "no `stereo:` block" in result.failure.reason

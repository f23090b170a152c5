"""``free_hand`` in trees: the operator's free hand pours into the glass for the time asked (its weight lands on the
glass), and an object the cell does not have fails the node with the reason."""

from __future__ import annotations

import pytest

import tactree
from tactree.backend_factory import create_backend


def test_the_free_hand_pours_into_the_glass_for_its_duration(write_spec) -> None:
    spec = tactree.load(write_spec("tactree: 1\nname: t\ncell: ar10_kitchen\ntree:\n  skill: free_hand\n  name: Pour\n"
                                   "  action: pour_into\n  object: glass\n  duration: 1.5s\n"))
    backend = create_backend("sim", spec, 0)
    result = tactree.run(spec, backend, rate=100.0)
    assert result.status == "SUCCESS", result.failure
    assert result.sim_time == pytest.approx(1.5, abs=0.05)
    rig = backend.velocity_arms["wearer"].rig
    assert rig.data.xfrc_applied[rig.model.body("object/glass").id, 2] < -0.5


def test_a_free_hand_action_on_a_missing_object_fails_the_node(write_spec) -> None:
    spec = write_spec("tactree: 1\nname: t\ncell: ar10_kitchen\ntree:\n  skill: free_hand\n  name: Pour\n  action: pour_into\n"
                      "  object: teapot\n")
    result = tactree.run(spec, rate=100.0)
    assert result.status == "FAILURE" and "no object `teapot`" in str(result.failure) and "Pour" in str(result.failure)

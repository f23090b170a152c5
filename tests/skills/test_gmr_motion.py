"""``gmr_motion`` in trees on the simulated PbD cell (thesis §6.3.5): the shipped model reproduces the demonstrated
pick-and-place on the big block and on the thinner one (the block ends where the demonstrations put it, held at the
demonstrated grip with more closure on the thin one), and a missing model or a grip past ``max_force`` fails the
node with the reason."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import tactree
from tactree.backend_factory import create_backend
from tactree.sim.panda import PLACE_AT
from tests.conftest import TASK_SPECS

PBD = TASK_SPECS / "pbd"


class Grips:
    """The grip and the closure at every frame."""

    wants_samples = False

    def __init__(self, backend) -> None:
        self.backend, self.rows = backend, []

    def start(self, tree) -> None:
        pass

    def frame(self, frame) -> None:
        hand = self.backend.hands["hand"]
        self.rows.append((float(np.linalg.norm(hand.tactile()[0])), float(hand.rig.closure().mean()),
                          float(self.backend.velocity_arms["panda"].position()[2])))

    def finish(self, result) -> None:
        pass


def carried(rows: np.ndarray) -> np.ndarray:
    """The frames between the grasp and the release with the block lifted off the table."""
    gripped = np.flatnonzero(rows[:, 0] > 0.5)
    index = np.arange(len(rows))
    return (index > gripped[0]) & (index < gripped[-1]) & (rows[:, 2] > 0.05)


def reproduce(spec: Path):
    loaded = tactree.load(spec)
    backend = create_backend("sim", loaded, 0)
    grips = Grips(backend)
    result = tactree.run(loaded, backend, rate=50.0, observers=[grips])
    block, _ = backend.velocity_arms["panda"].rig.block_pose()
    return result, block, np.array(grips.rows)


@pytest.mark.parametrize("spec", ["reproduce.yaml", "reproduce_thin_block.yaml"])
def test_the_shipped_model_puts_the_block_where_the_demonstrations_did(spec: str) -> None:
    result, block, rows = reproduce(PBD / spec)
    assert result.status == "SUCCESS", result.failure
    assert np.linalg.norm(block[:2] - PLACE_AT) < 0.01, f"block put down at {block[:2]}"
    assert np.median(rows[carried(rows), 0]) == pytest.approx(1.48, abs=0.1), "held at the demonstrated grip"


def test_the_thin_block_is_held_as_firmly_with_more_closure() -> None:
    _, _, big = reproduce(PBD / "reproduce.yaml")
    _, _, thin = reproduce(PBD / "reproduce_thin_block.yaml")
    closure = [np.median(r[carried(r), 1]) for r in (big, thin)]
    assert closure[1] > closure[0] + 0.1


def test_an_unknown_model_fails_the_node_naming_what_the_cell_has(write_spec) -> None:
    cell = (PBD / "cell.yaml").read_text().replace("../models/", f"{TASK_SPECS / 'models'}/").replace("model.json", str(PBD / "model.json"))
    write_spec(cell, "cell.yaml")
    spec = write_spec("tactree: 1\nname: t\ncell: cell.yaml\ntree:\n  skill: gmr_motion\n  name: Move\n  model: stacking\n")
    result = tactree.run(spec)
    assert result.status == "FAILURE" and "no motion model `stacking` (it has pick_and_place)" in str(result.failure)


def test_a_grip_past_max_force_fails_the_node_with_the_value(write_spec) -> None:
    cell = (PBD / "cell.yaml").read_text().replace("../models/", f"{TASK_SPECS / 'models'}/").replace("model.json", str(PBD / "model.json"))
    write_spec(cell, "cell.yaml")
    spec = write_spec("tactree: 1\nname: t\ncell: cell.yaml\ntree:\n  skill: gmr_motion\n  name: Move\n  model: pick_and_place\n"
                      "  max_force: 1.0\n")
    result = tactree.run(spec)
    assert result.status == "FAILURE" and "over max_force 1" in str(result.failure)
    assert "Move" in str(result.failure)

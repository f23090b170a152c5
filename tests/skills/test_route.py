"""R on the real simulated cell: the wires taken in the slide gap at the connector, paid out to the clip, lowered
into its mouth on a circle about the anchor and pushed through its neck (§3.3.7, Figs. 3.9–3.10).

The ground truth (which wires the clip's compartment retains) checks what the skill claims; the failures are the
ones its sensors see: no wire for the fingertip ToF, or fingers that clamp on nothing.
"""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np
import pytest

import tactree
from tactree.skills.route import taut_arc

PLACE_AND_ROUTE = """\
tactree: 1
name: route-lu11
tree:
  sequence:
    - skill: place_connector
      name: Place LU11
      connector: LU11
      indicator_threshold: 0.20
    - skill: route
      name: Route LU11
      pick_from: LU11
      clips: [clip2]
      up_hole: true
"""

ROUTE_ONLY = """\
tactree: 1
name: route-unplaced
tree:
  skill: route
  name: Route LU11
  pick_from: LU11
  clips: [clip2]
"""


def _run(tmp_path: Path, text: str):
    from tactree.sim.backend import SimBackend

    path = tmp_path / "spec.yaml"
    path.write_text(textwrap.dedent(text), encoding="utf-8")
    spec = tactree.load(path)
    world = SimBackend(spec.cell, seed=1)
    result = tactree.run(spec, backend=world, seed=1)
    return result, world


def test_taut_arc_keeps_the_wire_length_and_ends_on_the_line_through_the_target() -> None:
    anchor = np.array([0.0, 0.0, 0.03])
    held = np.array([0.11, 0.0, 0.036])
    target = np.array([0.08, 0.0, 0.016])
    points = taut_arc(anchor, held, target, steps=5)
    reach = np.linalg.norm(held - anchor)
    assert [np.linalg.norm(p - anchor) for p in points] == pytest.approx([reach] * 5)
    last = points[-1] - anchor
    aim = target - anchor
    assert np.linalg.norm(np.cross(last, aim)) == pytest.approx(0.0, abs=1e-12)  # anchor, target and the end in line
    assert [p[2] for p in points] == sorted((p[2] for p in points), reverse=True)  # coming down all the way


def test_route_pushes_the_wires_into_the_first_clip(tmp_path: Path) -> None:
    result, world = _run(tmp_path, PLACE_AND_ROUTE)
    assert result.status == "SUCCESS", result.failure
    assert world.truth.connector_locked("LU11")
    assert len(world.truth.wires_in_clip("clip2")) >= 2, world.truth.wires_in_clip("clip2")
    assert result.commands_left_after_halt == 0


def test_route_without_wires_at_the_anchor_fails_with_what_its_sensors_saw(tmp_path: Path) -> None:
    """The branch still hangs in the warehouse: the sweep past the empty holder finds no wire, or the fingers clamp on
    nothing past the clip; either way R fails at its node and says which."""
    result, world = _run(tmp_path, ROUTE_ONLY)
    assert result.status == "FAILURE"
    assert result.failure is not None and result.failure.node == "Route LU11"
    assert result.failure.reason.startswith(("no wire between the fingers: proximity", "no wire in the fingers at clip2: clamp closed")), \
        result.failure.reason
    assert world.truth.wires_in_clip("clip2") == []

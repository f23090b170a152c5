"""R on the real simulated cell: the wires taken in the slide gap at the connector, paid out to the clip, lowered
into its mouth on a circle about the anchor and pushed through its neck (§3.3.7, Figs. 3.9–3.10).

The ground truth (which wires the clip's compartment retains) checks what the skill claims; the failures are the
ones its sensors see: no wire for the fingertip ToF, fingers that clamp on nothing, or a clip the ToF check finds
without the wires.
"""

from __future__ import annotations

import textwrap
from pathlib import Path

import numpy as np
import pytest

import tactree
from tactree.backend import TOF_HEIGHT
from tactree.cell import DEFAULT_CELL, load_cell
from tactree.diagnostics import Diagnostics
from tactree.skills.bundle_grasp import Sweep
from tactree.skills.route import (
    CHECK_BEFORE,
    CLIP_CLEARANCE,
    CLIP_HALF_LENGTH,
    FINGER_HALF_REACH,
    RETAINED_BAND,
    SAG_PER_SPAN,
    check_bundle,
    clamp_overshoot,
    retention_failure,
    taut_arc,
)
from tactree.trees.runner import run_tree
from tests.conftest import TASK_SPECS

WIRES_ONLY = TASK_SPECS / "faults" / "wires_only.yaml"
"""The faults of bench/routing.py: the wires' stiffness and friction and the sensors' noise vary, the poses are exact."""

PLACE_THEN_ROUTE = """\
tactree: 1
name: {name}
tree:
  sequence:
    - skill: place_connector
      name: Place LU11
      connector: LU11
      indicator_threshold: 0.20
    - skill: route
      name: Route LU11
      pick_from: LU11
      clips: [{clips}]
      up_hole: true
"""
"""PC then R of LU11 through ``clips``; ``name`` names the spec."""

PLACE_AND_ROUTE = PLACE_THEN_ROUTE.format(name="route-lu11", clips="clip2") + """\
    - skill: route
      name: Resume LU11
      pick_from: LU11
      clips: [clip2]
      resume: true
"""

ROUTE_LINE = PLACE_THEN_ROUTE.format(name="route-lu11-line", clips="clip2, clip3, clip4, clip5")

ROUTE_ONLY = """\
tactree: 1
name: route-unplaced
tree:
  skill: route
  name: Route LU11
  pick_from: LU11
  clips: [clip2]
"""


def _run(tmp_path: Path, text: str, faults: Path | None = None):
    """Run ``text`` on the sim, seed 1, nominal or under the faults file ``faults``; the result, the world, the
    compiled tree and the wires each clip retained before the run (the ground truth of :meth:`GroundTruth.audit`)."""
    from tactree.backend_factory import create_backend

    path = tmp_path / "spec.yaml"
    path.write_text(textwrap.dedent(text), encoding="utf-8")
    spec = tactree.load(path)
    world = create_backend("sim", spec, 1, tactree.load_faults(faults, spec.cell) if faults is not None else None)
    root = tactree.compile(spec, world)
    before = world.truth.audit()["clips"]
    try:
        result = run_tree(root, world, seed=1)
    finally:
        world.close()
    return result, world, root, before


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


def _sweep_seeing(low_centre: float, high_centre: float, radius: float) -> Sweep:
    """The sweep that saw wire centres from ``low_centre`` to ``high_centre``: the ray, TOF_HEIGHT over the tips, meets
    the top wire's top first and the bottom wire's bottom last."""
    return Sweep(0.05, 0.0, high_centre + radius - TOF_HEIGHT, low_centre - radius - TOF_HEIGHT, 0.004)


@pytest.mark.parametrize(("low", "high", "held"), [  # wire centres seen, mm over the channel's floor wire
    (0.0, 0.0, True),                              # one layer on the channel's floor
    (0.0, 2.4, True),                              # two layers (the wire is 2.4 mm thick)
    (-2.5, 2.4, True),                             # a held wire sagging a little on the anchor side
    (-5.0, 0.0, False),                            # a wire that missed the clip, on its way to the board
    (0.0, 9.0, False),                             # a wire riding over the clip's top
])
def test_retention_failure_compares_the_heights_seen_with_the_line_into_the_channel(low: float, high: float, held: bool) -> None:
    cell = load_cell(DEFAULT_CELL, Diagnostics())
    r = cell.wire.radius
    floor = cell.clip_pose("clip3").p_world[2] + 0.0004  # the line from a higher anchor, CHECK_BEFORE before the clip
    sweep = _sweep_seeing(floor + low * 1e-3, floor + high * 1e-3, r)
    reason = retention_failure(cell, "clip3", sweep, 0.02, floor)
    if held:
        assert reason is None
    else:
        assert reason is not None and reason.startswith("wires not retained by clip3: proximity saw wire centres at ")
        assert f"(± {RETAINED_BAND * 1e3:.0f} mm)" in reason


@pytest.mark.parametrize(("low", "span", "held"), [  # lowest wire centre seen (mm under the line), span anchor→clip (m)
    (-5.9, 0.17, True),   # slack wires 17 cm from the connector, sagging as measured before clip2
    (-3.5, 0.17, True),
    (-6.5, 0.17, False),  # lower still: on the way to the board
    (-5.0, 0.04, False),  # as low over a 4 cm span: the wires missed the clip
])
def test_retention_failure_allows_for_the_sag_of_a_long_span(low: float, span: float, held: bool) -> None:
    cell = load_cell(DEFAULT_CELL, Diagnostics())
    floor = cell.clip_pose("clip3").p_world[2] + 0.0004
    sweep = _sweep_seeing(floor + low * 1e-3, floor + 2.4e-3, cell.wire.radius)
    sag = SAG_PER_SPAN * span
    reason = retention_failure(cell, "clip3", sweep, 0.02, floor, sag=sag)
    if held:
        assert reason is None
    else:
        assert reason is not None and f"(+{RETAINED_BAND * 1e3:.0f}/−{(RETAINED_BAND + sag) * 1e3:.1f} mm)" in reason


def test_retention_failure_when_nothing_is_seen_before_the_clip() -> None:
    cell = load_cell(DEFAULT_CELL, Diagnostics())
    reason = retention_failure(cell, "clip3", Sweep(0.05, 0.004, None, None, 0.0231), 0.02, 0.02)
    assert reason == "wires not retained by clip3: no wire 13 mm before it: proximity nearest 23.1 mm > 20.0 mm sweeping 50…4 mm"
    glimpse = retention_failure(cell, "clip3", Sweep(0.05, 0.004, None, None, 0.0191), 0.02, 0.02)
    assert glimpse == ("wires not retained by clip3: no wire 13 mm before it: proximity under 20.0 mm on fewer than 3 readings "
                       "in a row (nearest 19.1 mm) sweeping 50…4 mm")


def test_check_bundle_lies_on_the_line_from_the_anchor_into_the_channel() -> None:
    cell = load_cell(DEFAULT_CELL, Diagnostics())
    seat = np.asarray(cell.clip_pose("clip3").p_world)
    anchor = seat + np.array([-0.08, 0.0, 0.008])  # the clip before, 8 cm back and 8 mm higher
    bundle = check_bundle(cell, "clip3", anchor)
    assert bundle.at.p_world[0] == pytest.approx(seat[0] - CHECK_BEFORE)
    assert bundle.at.p_world[1] == pytest.approx(seat[1])
    assert bundle.bottom == pytest.approx(seat[2] + 0.008 * CHECK_BEFORE / 0.08)
    assert bundle.top == pytest.approx(bundle.bottom + 2 * cell.wire.radius)


def test_clamp_overshoot_keeps_the_fingers_clear_of_the_next_clip_on_the_line() -> None:
    """clip4 stands 4 cm past clip3 on its line: clamped 3 cm past clip3, the fingers (6 mm along the wires each side)
    would come down on it; clip2 has clip3 8 cm on, and clip5 is the last on its line."""
    cell = load_cell(DEFAULT_CELL, Diagnostics())
    assert clamp_overshoot(cell, "clip3", 0.03) == pytest.approx(0.04 - CLIP_HALF_LENGTH - FINGER_HALF_REACH - CLIP_CLEARANCE)
    assert clamp_overshoot(cell, "clip2", 0.03) == 0.03
    assert clamp_overshoot(cell, "clip5", 0.03) == 0.03


def test_route_pushes_the_wires_into_the_first_clip_and_a_resumed_route_sees_them_there(tmp_path: Path) -> None:
    """R succeeds only once its ToF check found the wires on the line into clip2; a second R with ``resume`` makes
    that check again and has nothing left to route."""
    result, world, root, _ = _run(tmp_path, PLACE_AND_ROUTE)
    assert result.status == "SUCCESS", result.failure
    assert world.truth.connector_locked("LU11")
    assert len(world.truth.wires_in_clip("clip2")) >= 2, world.truth.wires_in_clip("clip2")
    (resumed,) = [n for n in root.iterate() if n.name == "Resume LU11"]
    assert resumed.feedback_message == "LU11's wires already in clip2"
    assert result.commands_left_after_halt == 0


# the whole line takes half a minute; the first clip (above) is the default suite's short version
@pytest.mark.slow
def test_route_lays_the_wires_in_every_clip_of_the_line(tmp_path: Path) -> None:
    """The whole LU11 line, four clips 4–8 cm apart, with the wires' stiffness and friction drawn as bench/routing.py
    draws them: R succeeds and every clip retains all three wires. R does not succeed on every draw (the bench measures
    how often; on the nominal wires it fails clip3's check), and this is one where it does, kept as a check that a
    change does not break the route that works."""
    result, world, _, _ = _run(tmp_path, ROUTE_LINE, WIRES_ONLY)
    assert result.status == "SUCCESS", result.failure
    held = {clip: sorted(world.truth.wires_in_clip(clip)) for clip in ("clip2", "clip3", "clip4", "clip5")}
    assert all(wires == ["LU11/wire0", "LU11/wire1", "LU11/wire2"] for wires in held.values()), held


def test_route_without_wires_at_the_anchor_fails_with_what_its_sensors_saw(tmp_path: Path) -> None:
    """The branch still hangs in the warehouse: the sweep past the empty holder finds no wire, or the fingers clamp on
    nothing past the clip (and then the clip check finds no wire held); either way R fails at its node, says which, and has put no wire into the clip (a tail
    that settled from the warehouse across clip2 may lie in it from the start)."""
    result, world, _, before = _run(tmp_path, ROUTE_ONLY)
    assert result.status == "FAILURE"
    assert result.failure is not None and result.failure.node == "Route LU11"
    reason = result.failure.reason
    assert reason.startswith("no wire between the fingers: proximity") or (
        reason.startswith("wires not retained by clip2: ") and "; no wire in the fingers at clip2: clamp closed" in reason), reason
    assert set(world.truth.wires_in_clip("clip2")) <= set(before["clip2"])

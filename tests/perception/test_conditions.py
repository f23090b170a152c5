"""The built-in conditions on a dryrun backend: what each one reads, its verdict, value, threshold and sentence.

Sensor readings are set with the dryrun backend's scripted faults (a
proximity reading, a wrist force, a dead tactile sensor) or by moving the arm
into a holder's seat, where the dryrun contact model shifts the tactile
pattern. Params are built through the models, so bare numbers are read in the
field's unit (mm for ``threshold`` / ``max_distance`` / ``min_width``).
"""

from __future__ import annotations

import pytest

import tactree.perception
from tactree.context import RunContext
from tactree.perception.tactile_indicator import indicator_norm
from tactree.registry import ConditionInfo, GuardResult, Registry
from tactree.sim.cell_description import DEFAULT_CELL, load_cell
from tactree.sim.dryrun import DryrunBackend, DryrunFaults
from tactree.trees.diagnostics import Diagnostics

PERIOD = 0.02


@pytest.fixture(scope="module")
def cell():
    diags = Diagnostics()
    loaded = load_cell(DEFAULT_CELL, diags)
    assert not diags.items
    return loaded


@pytest.fixture(scope="module")
def conditions() -> dict[str, ConditionInfo]:
    registry = Registry()
    tactree.perception.register(registry)
    return {name: registry.get("condition", name) for name in registry.names("condition")}


def check(conditions, backend, name: str, **params) -> GuardResult:
    info = conditions[name]
    return info.evaluate(info.params.model_validate(params), RunContext(backend))


def world(cell, **faults) -> DryrunBackend:
    return DryrunBackend(cell, DryrunFaults.model_validate(faults))


def test_the_four_builtin_conditions_are_registered(conditions):
    assert sorted(conditions) == ["force_below", "grasped", "tactile_indicator_above", "wire_present"]


# -- tactile_indicator_above -----------------------------------------------------


def test_tactile_indicator_above_fails_at_rest(cell, conditions):
    result = check(conditions, world(cell), "tactile_indicator_above")
    assert result == GuardResult(False, pytest.approx(0.0, abs=1e-12), 0.2e-3, "indicator 0.00 mm < 0.20 mm")


def test_tactile_indicator_above_passes_with_the_finger_in_the_seat(cell, conditions):
    backend = world(cell)
    seat = cell.holders["holder_LU11"].pose.pose()
    command = backend.arms["left"].move_to(seat, 1.0)
    while not command.done:
        backend.step(PERIOD)
    expected = indicator_norm(backend.grippers["left"].tactile())
    result = check(conditions, backend, "tactile_indicator_above", threshold=0.2)  # bare mm
    assert expected > 0.2e-3
    assert result.ok is True
    assert result.value == pytest.approx(expected)
    assert result.threshold == pytest.approx(0.2e-3)
    assert result.message == f"indicator {expected * 1e3:.2f} mm ≥ 0.20 mm"
    higher = check(conditions, backend, "tactile_indicator_above", threshold="5mm")
    assert (higher.ok, higher.threshold) == (False, pytest.approx(5e-3))


def test_tactile_indicator_above_reads_zero_from_a_dead_sensor(cell, conditions):
    backend = world(cell, signals=[{"signal": "tactile_dead", "device": "left"}])
    seat = cell.holders["holder_LU11"].pose.pose()
    command = backend.arms["left"].move_to(seat, 1.0)
    while not command.done:
        backend.step(PERIOD)
    result = check(conditions, backend, "tactile_indicator_above")
    assert result.ok is False
    assert result.value == 0.0


# -- wire_present ------------------------------------------------------------------


def test_wire_present_with_the_nominal_reading(cell, conditions):
    result = check(conditions, world(cell), "wire_present")
    assert result == GuardResult(True, DryrunBackend.NOMINAL_PROXIMITY, 0.010, "proximity 6.0 mm ≤ 10.0 mm")


def test_wire_present_fails_when_nothing_is_in_range(cell, conditions):
    backend = world(cell, signals=[{"signal": "proximity", "device": "left", "value": None}])
    assert check(conditions, backend, "wire_present") == GuardResult(False, None, 0.010, "proximity: nothing in range")


def test_wire_present_fails_when_the_reading_is_too_far(cell, conditions):
    backend = world(cell, signals=[{"signal": "proximity", "device": "left", "value": 0.015}])
    assert check(conditions, backend, "wire_present") == GuardResult(False, 0.015, 0.010, "proximity 15.0 mm > 10.0 mm")
    tighter = check(conditions, world(cell), "wire_present", max_distance=5)  # bare mm
    assert tighter == GuardResult(False, 0.006, 0.005, "proximity 6.0 mm > 5.0 mm")


def test_wire_present_accepts_a_reading_at_the_limit(cell, conditions):
    backend = world(cell, signals=[{"signal": "proximity", "device": "left", "value": 0.010}])
    assert check(conditions, backend, "wire_present").ok is True


# -- force_below -----------------------------------------------------------------


def test_force_below_passes_with_an_unloaded_wrist(cell, conditions):
    assert check(conditions, world(cell), "force_below") == GuardResult(True, 0.0, 28.0, "force 0.0 N < 28.0 N")


@pytest.mark.parametrize(("force", "ok", "rel"), [(27.9, True, "<"), (28.0, False, "≥"), (35.0, False, "≥")])
def test_force_below_compares_the_force_norm_with_the_limit(cell, conditions, force, ok, rel):
    result = check(conditions, world(cell, wrist_force={"left": force}), "force_below", limit="28N")
    assert result == GuardResult(ok, pytest.approx(force), 28.0, f"force {force:.1f} N {rel} 28.0 N")


def test_force_below_reads_the_named_arm(cell, conditions):
    backend = world(cell, wrist_force={"right": 40.0})
    assert check(conditions, backend, "force_below", arm="left").ok is True
    assert check(conditions, backend, "force_below", arm="right").ok is False


# -- grasped ---------------------------------------------------------------------


def test_grasped_passes_with_fingers_stopped_on_something(cell, conditions):
    backend = world(cell)
    command = backend.grippers["left"].move(0.0, 0.05, 20.0)
    while not command.done:
        backend.step(PERIOD)
    assert check(conditions, backend, "grasped") == GuardResult(True, pytest.approx(0.002), 0.5e-3, "gripper width 2.0 mm > 0.5 mm")


def test_grasped_fails_when_the_fingers_closed_on_nothing(cell, conditions):
    backend = world(cell, signals=[{"signal": "proximity", "device": "left", "value": None}])
    command = backend.grippers["left"].move(0.0, 0.05, 20.0)
    while not command.done:
        backend.step(PERIOD)
    assert check(conditions, backend, "grasped") == GuardResult(False, 0.0, 0.5e-3, "gripper width 0.0 mm ≤ 0.5 mm")


def test_grasped_uses_min_width_in_mm(cell, conditions):
    result = check(conditions, world(cell), "grasped", min_width=50)  # the open gripper is 40 mm wide
    assert result == GuardResult(False, 0.04, 0.05, "gripper width 40.0 mm ≤ 50.0 mm")

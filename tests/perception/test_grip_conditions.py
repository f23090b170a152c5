"""The grip-force guards of ch. 5 on the simulated AR10: ``grip_force_below``, ``grip_force_above`` (the object still
held) and ``grip_force_in_band``, whose band must hold for ``hold`` seconds before it says so."""

from __future__ import annotations

import numpy as np

import tactree
from tactree.context import RunContext
from tactree.perception.conditions import (
    GripForceAboveParams,
    GripForceBelowParams,
    GripForceInBandParams,
    grip_force_above,
    grip_force_below,
    grip_force_in_band,
)
from tactree.perception.vibrotactile import grip_strength
from tactree.sim.hand_backend import HandBackend
from tests.conftest import TASK_SPECS


def pressed_hand() -> tuple[HandBackend, RunContext, float]:
    """The AR10 closed to 60 % on its ball and settled; the thumb's grip strength then."""
    backend = HandBackend(tactree.load(TASK_SPECS / "hitl_ar10_fixed_object.yaml").cell, seed=2)
    ctx = RunContext(backend)
    hand = backend.hands["hand"]
    hand.set_velocity(np.full(10, -0.6 * 5400 / 2.0))
    for _ in range(200):
        backend.step(0.01)
    hand.stop()
    for _ in range(50):
        backend.step(0.01)
    return backend, ctx, grip_strength(hand.tactile()[0])


def test_grip_force_below_reads_the_thumb() -> None:
    backend, ctx, grip = pressed_hand()
    assert grip > 1.0
    ok = grip_force_below(GripForceBelowParams(limit=grip + 0.5), ctx)
    over = grip_force_below(GripForceBelowParams(limit=grip - 0.5), ctx)
    assert ok.ok and not over.ok
    assert abs(over.value - ok.value) < 0.1 and "grip strength" in over.message and " N" in over.message


def test_grip_force_above_says_the_object_is_held_until_the_grip_falls_under_it() -> None:
    backend, ctx, grip = pressed_hand()
    held = grip_force_above(GripForceAboveParams(limit=grip - 0.5), ctx)
    lost = grip_force_above(GripForceAboveParams(limit=grip + 0.5), ctx)
    assert held.ok and not lost.ok
    assert "grip strength" in lost.message and "≤" in lost.message


def test_grip_force_in_band_holds_for_its_hold_time_first() -> None:
    backend, ctx, grip = pressed_hand()
    params = GripForceInBandParams(target=round(grip, 1), tolerance=0.2, hold=0.5)
    verdicts = []
    for _ in range(70):
        verdicts.append(grip_force_in_band(params, ctx).ok)
        backend.step(0.01)
    assert not verdicts[0] and not any(verdicts[:45]) and all(verdicts[55:])
    away = grip_force_in_band(GripForceInBandParams(target=grip + 1.0, hold=0.0), ctx)
    assert not away.ok and "off" in away.message

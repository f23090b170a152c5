"""The Table 5.1 metric and the nested cross-validation of §5.4.2, on hand-built state paths and a small synthetic
data set (the bench runs it on the simulated hands)."""

from __future__ import annotations

import numpy as np

from tactree.perception.phase_validation import decoding_is_correct, nested_cross_validation

PRESS = 0.5


def test_a_progression_through_adjacent_states_is_correct() -> None:
    strength = np.linspace(0, 2, 8)
    assert decoding_is_correct([0, 0, 1, 1, 2, 2, 2, 2], strength, press=PRESS)
    assert not decoding_is_correct([1, 1, 1, 2, 2, 2, 2, 2], strength, press=PRESS)  # does not start in the first state
    assert not decoding_is_correct([0, 0, 2, 2, 2, 2, 2, 2], strength, press=PRESS)  # skips a phase
    assert not decoding_is_correct([0, 1, 2, 1, 2, 2, 2, 2], strength, press=PRESS)  # goes back
    assert not decoding_is_correct([0] * 8, strength, press=PRESS)  # never leaves free motion though it presses
    assert decoding_is_correct([0] * 8, np.full(8, 0.1), press=PRESS)  # a grasp that never presses may stay there


def synthetic_levels(rng: np.random.Generator) -> list[list[list[np.ndarray]]]:
    """Four velocity levels of three grasps each, one finger: rest, a linear press to the closure's force, hold."""
    levels = []
    for speed in (0.4, 0.6, 0.8, 1.0):
        grasps = []
        for closure in (0.6, 0.8, 1.0):
            t = np.arange(0, closure / speed + 1.5, 0.02)
            force = 6.0 * np.maximum(np.minimum(t * speed, closure) - 0.3, 0.0)
            grasps.append([np.stack([0.2 * force, force], axis=1) + rng.normal(0, 0.02, (len(t), 2))])
        levels.append(grasps)
    return levels


def test_the_nested_cross_validation_scores_each_held_out_level() -> None:
    folds = nested_cross_validation(synthetic_levels(np.random.default_rng(0)), 2, press=PRESS, floors=(1e-3, 1e-2))
    assert [f.held_out for f in folds] == [0, 1, 2, 3]
    assert all(f.floor in (1e-3, 1e-2) and set(f.inner) == {1e-3, 1e-2} for f in folds)
    assert all(0 <= f.score <= 3 for f in folds)
    # the two firmer grasps of each level are decoded free, then pressing; the lightest press (1.8 N) falls in the
    # first state of a 2-state model fitted to presses up to 4.2 N, and does not count
    assert [f.score for f in folds] == [2.0, 2.0, 2.0, 2.0]

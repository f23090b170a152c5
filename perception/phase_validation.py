"""How well phase HMMs generalise to grasps they were not trained on: the nested cross-validation of thesis §5.4.2 and
the metric of Table 5.1.

**The metric.** A grasp's decoding is correct when its most probable state path (posterior decoding, Eq. 5.2)
describes it as a progression through adjacent phases: it starts in the first state and only ever stays or moves
one state forward. The thesis states that much. We add one condition, so that a model that never leaves its first
state does not pass: a grasp that ends pressing (its final grip strength over ``press``) must have left the first
state by its end. A fold's score is the number of its grasps decoded correctly, averaged over the hand's
sensorized fingers (one model each), so it can be fractional.

**The nested cross-validation.** The outer loop holds out one velocity level (10 grasps, one per closure level)
and trains on the other three; inside, a 3-fold cross-validation over those three levels picks the
hyperparameter (the floor on the emissions' variances) by the same metric; the winner is retrained on the 30
grasps and scored on the held-out 10.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from tactree.perception.phase_hmm import PhaseModel, train_phase_model

__all__ = ["decoding_is_correct", "FoldResult", "nested_cross_validation", "VARIANCE_FLOORS"]

VARIANCE_FLOORS = (1e-4, 1e-3, 1e-2)
"""The inner loop's candidates for the emissions' variance floor [observation unit²]."""

Grasp = Sequence[np.ndarray]
"""One grasp: a tactile sequence (T, features) per sensorized finger."""


def decoding_is_correct(states: np.ndarray, strength: np.ndarray, *, press: float) -> bool:
    """Whether a decoded state path (T,) describes a grasp whose grip strength is ``strength`` (T,) as a progression."""
    states = np.asarray(states)
    steps = np.diff(states)
    if states[0] != 0 or np.any((steps != 0) & (steps != 1)):
        return False
    return not (np.asarray(strength)[-1] > press and states[-1] == 0)


def _score(models: Sequence[PhaseModel], grasps: Sequence[Grasp], press: float) -> float:
    """Correct decodings among ``grasps``, averaged over fingers."""
    per_finger = [sum(decoding_is_correct(m.map_states(g[f]), np.linalg.norm(g[f], axis=1), press=press) for g in grasps)
                  for f, m in enumerate(models)]
    return float(np.mean(per_finger))


def _train(grasps: Sequence[Grasp], n_states: int, floor: float, seed: int) -> list[PhaseModel]:
    fingers = len(grasps[0])
    return [train_phase_model([g[f] for g in grasps], n_states, seed=seed, min_covar=floor) for f in range(fingers)]


@dataclass(frozen=True)
class FoldResult:
    """One outer fold: the held-out level, the chosen variance floor, and the test score (of 10)."""

    held_out: int
    floor: float
    score: float
    inner: dict[float, float]
    """Mean inner-validation score of each candidate floor."""


def nested_cross_validation(levels: Sequence[Sequence[Grasp]], n_states: int, *, press: float,
                            floors: Sequence[float] = VARIANCE_FLOORS, seed: int = 0) -> list[FoldResult]:
    """The nested cross-validation over ``levels`` (one list of grasps per velocity level)."""
    results = []
    for out, test in enumerate(levels):
        train_levels = [lv for i, lv in enumerate(levels) if i != out]
        inner: dict[float, float] = {}
        for floor in floors:
            scores = []
            for val, held in enumerate(train_levels):
                fit = [g for i, lv in enumerate(train_levels) if i != val for g in lv]
                scores.append(_score(_train(fit, n_states, floor, seed), held, press))
            inner[floor] = float(np.mean(scores))
        best = max(floors, key=lambda f: (inner[f], -f))
        models = _train([g for lv in train_levels for g in lv], n_states, best, seed)
        results.append(FoldResult(out, best, _score(models, test, press), inner))
    return results

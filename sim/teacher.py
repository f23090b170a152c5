"""A simulated teacher for kinesthetic demonstrations (thesis §6.3.5): a person who guides the Panda's end effector
by hand through a pick-and-place — approach, descend, grasp, lift, transport, lower, release, retreat — while the
grip is theirs to set through the shared-autonomy interface.

The hand's path is a chain of minimum-jerk moves between waypoints, each a little off where a person would put it
(``jitter``) and each taking its own time (``pace``), so no two demonstrations are alike. At the grasp and at the
release the teacher stops the arm and waits until the grip is done (:meth:`KinestheticTeacher.release_hold`): the
caller (the recorder) reports it. The teacher pulls the arm along the planned path as a hand on the flange would:
the commanded velocity is the path's plus a pull toward where the hand is now.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tactree.planners.minimum_jerk import minimum_jerk

__all__ = ["KinestheticTeacher", "Move", "PHASES", "plan_demonstration"]

PULL = 4.0
"""How fast the teacher's hand takes out the gap between the arm and where it is [1/s]."""
PHASES = ("approach", "descend", "grasp", "lift", "transport", "lower", "release", "retreat", "rest")
"""The phases of a demonstration, in order."""


@dataclass(frozen=True)
class Move:
    """One phase: a minimum-jerk move to ``goal`` in ``duration`` seconds, or (``goal`` None) a stop the grip ends."""

    phase: str
    goal: np.ndarray | None
    duration: float


def plan_demonstration(start: np.ndarray, pick: np.ndarray, place: np.ndarray, rng: np.random.Generator, *,
                       jitter: float = 0.003, pace: tuple[float, float] = (0.85, 1.2)) -> list[Move]:
    """The moves of one demonstration from the tool-centre point ``start`` to grasp at ``pick`` and put down at
    ``place`` (both the tool-centre point's positions at the grasp) [m]; ``jitter`` [m] is the spread of each
    waypoint, ``pace`` the range of a move's time factor."""
    def near(p: np.ndarray) -> np.ndarray:
        return np.asarray(p, dtype=float) + rng.normal(0.0, jitter, 3) * np.array([1.0, 1.0, 0.3])

    def took(seconds: float) -> float:
        return seconds * float(rng.uniform(*pace))

    above = float(rng.uniform(0.06, 0.09))
    lift = float(rng.uniform(0.08, 0.12))
    over_pick = near(pick + [0, 0, above])
    at_pick = near(pick)
    up = at_pick + [0, 0, lift]
    over_place = near(place + [0, 0, lift])
    at_place = near(place + [0, 0, 0.002])
    return [Move("approach", over_pick, took(2.5)), Move("descend", at_pick, took(1.5)), Move("grasp", None, 0.0),
            Move("lift", up, took(1.5)), Move("transport", over_place, took(2.5)), Move("lower", at_place, took(1.5)),
            Move("release", None, 0.0), Move("retreat", at_place + [0, 0, above], took(1.5)), Move("rest", None, 0.5)]


class KinestheticTeacher:
    """Walks through a demonstration's moves; :meth:`velocity` is the hand's pull on the arm at each step."""

    def __init__(self, moves: list[Move], start: np.ndarray) -> None:
        self.moves = moves
        self.index = 0
        self._from = np.asarray(start, dtype=float)
        self._t0 = 0.0
        self._held = False

    @property
    def phase(self) -> str:
        return self.moves[self.index].phase if self.index < len(self.moves) else "done"

    @property
    def done(self) -> bool:
        return self.index >= len(self.moves)

    def release_hold(self, t: float) -> None:
        """The grip is done (the grasp held, the object let go): go on with the next move at time ``t``."""
        if self.moves[self.index].goal is None and self.phase in ("grasp", "release"):
            self._advance(t)

    def velocity(self, t: float, tcp: np.ndarray) -> np.ndarray:
        """The velocity the teacher moves the tool-centre point at, at time ``t`` [s], it being at ``tcp``."""
        if self.done:
            return np.zeros(3)
        move = self.moves[self.index]
        if move.goal is None:
            if move.duration and t - self._t0 >= move.duration:
                self._advance(t)
            return PULL * (self._from - tcp)
        where, speed = minimum_jerk(self._from, move.goal, move.duration, t - self._t0)
        if t - self._t0 >= move.duration:
            self._advance(t)
        return speed + PULL * (where - tcp)

    def _advance(self, t: float) -> None:
        move = self.moves[self.index]
        if move.goal is not None:
            self._from = move.goal
        self.index += 1
        self._t0 = t

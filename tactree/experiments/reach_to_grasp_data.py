"""Reach-to-grasp data sets made in simulation (thesis §7.4.1): for each grasp type of a hand, five demonstrations
from the open hand to the type's final grasp, DTW-aligned and resampled to 5 s at 100 Hz.

The thesis's sets were recorded with a data glove driving the UB Hand IV's model and the real AR10; they are not
public. Each demonstration here has the structure of such a recording:

* **The final posture is found on the object** (:func:`final_posture`): the hand, at the type's preshape, closes on
  the type's object in MuJoCo (:mod:`tactree.sim.grasp_rig`); each finger stops where it meets it, and the glove's
  set-point goes :data:`~tactree.experiments.grasp_types.SQUEEZE` further, which is what grips. The object stands a
  little differently in each trial (:data:`PLACEMENT_SCATTER`), so the final postures differ as a person's do.
* **Human-like timing** (:func:`demonstration`): the hand opens to its preshape during the reach (maximum aperture at
  about a third of the movement), waits while the arm transports it, and closes on the object; each joint follows a
  minimum-jerk profile (Flash & Hogan 1985), the thumb leading and each finger lagging the one before it, a digit's
  last joint lagging its first. Durations, lags and the preshape's amplitude vary from trial to trial
  (:data:`TIMING`), and the glove adds its noise (:data:`GLOVE_NOISE`).
* **Alignment** as in §7.4.1: every trial of a type is warped by DTW onto the one of median duration, and all are
  resampled to :data:`DURATION` at :data:`RATE`.

``python -m tactree.experiments.reach_to_grasp_data HAND OUT.npz [--seed N]`` writes a set.
"""

from __future__ import annotations

import argparse
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from tactree.experiments.grasp_types import GRASP_TYPES, SQUEEZE, GraspType
from tactree.planners.dtw import warp_onto
from tactree.planners.minimum_jerk import minimum_jerk_share
from tactree.sim.grasp_rig import HAND_JOINTS, GraspObject, RigHand, build_grasp_rig, joint_ranges

__all__ = ["ReachToGraspSet", "generate", "close_on", "final_posture", "demonstration", "RATE", "DURATION", "TRIALS", "TIMING",
           "GLOVE_NOISE", "PLACEMENT_SCATTER", "load_set"]

RATE = 100.0
"""Samples per second of the aligned trajectories (§7.4.1)."""
DURATION = 5.0
"""Length of the aligned trajectories [s] (§7.4.1)."""
TRIALS = 5
"""Demonstrations per grasp type (§7.4.1)."""
PLACEMENT_SCATTER = 0.002
"""Standard deviation of where the object stands from trial to trial, per axis [m]."""
GLOVE_NOISE = 0.004
"""Standard deviation of the data glove's joint-angle noise [rad]."""
TIMING = {"duration": (4.3, 5.7), "aperture": (0.28, 0.40), "closing": (0.45, 0.58), "closed": (0.78, 0.9),
          "finger_lag": (0.02, 0.07), "distal_lag": (0.06, 0.16), "amplitude": (0.8, 1.2)}
"""Trial-to-trial ranges (uniform) of the demonstrations' timing: the raw duration [s]; the end of the opening, the
start and the end of the closing as shares of it; each digit's lag behind the one before it and a digit's last joint
behind its first [s]; the preshape's amplitude."""
_STOPPED_SHORT = 0.05
"""How far short of its set-point a joint must have stopped to count as stopped by the object [rad]."""


@dataclass(frozen=True)
class ReachToGraspSet:
    """A data set: ``trajectories[g, k]`` is trial k of grasp type g, shape (samples, joints) [rad] at ``rate`` Hz."""

    hand: str
    joints: tuple[str, ...]
    grasps: tuple[str, ...]
    trajectories: np.ndarray
    rate: float
    seed: int

    def save(self, path: Path) -> None:
        """Write the set to ``path`` (``.npz``: the trajectories as float32, the rest as JSON)."""
        np.savez_compressed(path, trajectories=self.trajectories.astype(np.float32),
                            meta=np.array(json.dumps({"hand": self.hand, "joints": self.joints, "grasps": self.grasps,
                                                      "rate": self.rate, "seed": self.seed})))


def load_set(path: Path) -> ReachToGraspSet:
    """A set written by :meth:`ReachToGraspSet.save`."""
    with np.load(path, allow_pickle=False) as f:
        meta = json.loads(str(f["meta"]))
        return ReachToGraspSet(meta["hand"], tuple(meta["joints"]), tuple(meta["grasps"]), f["trajectories"].astype(float),
                               float(meta["rate"]), int(meta["seed"]))


def close_on(hand: RigHand, grasp: GraspType, rng: np.random.Generator) -> tuple[np.ndarray, set[str], np.ndarray]:
    """Close the hand from ``grasp``'s preshape on its object, standing within :data:`PLACEMENT_SCATTER` of its place:
    the joint angles where the hand came to rest [rad], the digits touching the object, and the joints' ranges."""
    at = np.asarray(grasp.obj.at) + rng.normal(0.0, PLACEMENT_SCATTER, 3)
    obj = GraspObject(grasp.obj.shape, grasp.obj.size, tuple(at), grasp.obj.quat, grasp.obj.mass, grasp.obj.friction)  # type: ignore[arg-type]
    rig = build_grasp_rig(hand, obj)
    rig.place(np.clip(grasp.preshape, rig.ranges[:, 0], rig.ranges[:, 1]))
    rest = rig.close(np.asarray(grasp.targets))
    return rest, rig.contact()[1], rig.ranges


def final_posture(hand: RigHand, grasp: GraspType, rng: np.random.Generator) -> np.ndarray:
    """The glove's final set-points for one trial of ``grasp`` [rad]: where the hand came to rest on the object
    (:func:`close_on`), each joint of a digit touching it that stopped short of its set-point driven
    :data:`SQUEEZE` further toward it, within the joint's range."""
    rest, touching, ranges = close_on(hand, grasp, rng)
    targets = np.asarray(grasp.targets)
    digit = [j.split("/")[0] for j in HAND_JOINTS[hand]]
    short = np.array([d in touching for d in digit]) & (np.abs(targets - rest) > _STOPPED_SHORT)
    final = np.where(short, rest + np.sign(targets - rest) * SQUEEZE[hand], targets)
    return np.clip(final, ranges[:, 0], ranges[:, 1])


def demonstration(hand: RigHand, grasp: GraspType, final: np.ndarray, rng: np.random.Generator, rate: float = RATE) -> np.ndarray:
    """One raw demonstration of ``grasp`` ending at ``final`` [rad], shape (samples, joints), with the timing of
    :data:`TIMING` drawn from ``rng`` and the glove's noise. The preshape stays within the joints' ranges."""
    u = {k: rng.uniform(*TIMING[k]) for k in ("duration", "aperture", "closing", "closed", "amplitude")}
    total = u["duration"]
    joints = HAND_JOINTS[hand]
    digits = list(dict.fromkeys(j.split("/")[0] for j in joints))
    per_digit = len(joints) // len(digits)
    # the thumb first, each digit after the one before it; a digit's last joint after its first
    digit_lag = np.concatenate([[0.0], np.cumsum(rng.uniform(*TIMING["finger_lag"], len(digits) - 1))])
    distal_lag = rng.uniform(*TIMING["distal_lag"], len(digits))
    ranges = joint_ranges(hand)
    t = np.arange(int(round(total * rate))) / rate
    pre = np.clip(np.asarray(grasp.preshape) * u["amplitude"], ranges[:, 0], ranges[:, 1])
    out = np.zeros((len(t), len(joints)))
    for j in range(len(joints)):
        d, k = divmod(j, per_digit)
        lag = digit_lag[d] + (distal_lag[d] if k == per_digit - 1 else 0.0)
        open_end = u["aperture"] * total + lag / 2
        close_start, close_end = u["closing"] * total + lag, u["closed"] * total + lag
        out[:, j] = pre[j] * minimum_jerk_share(t / open_end) + (final[j] - pre[j]) * minimum_jerk_share(
            (t - close_start) / (close_end - close_start))
    return out + rng.normal(0.0, GLOVE_NOISE, out.shape)


def _align(trials: list[np.ndarray], rate: float) -> np.ndarray:
    """The trials warped by DTW onto the one of median duration, then resampled to :data:`DURATION` at ``rate``."""
    reference = trials[int(np.argsort([len(x) for x in trials])[len(trials) // 2])]
    scale = np.concatenate(trials).std(axis=0) + 1e-6
    keys = np.arange(reference.shape[1])
    stride = max(1, int(round(rate / 20.0)))
    samples = int(round(DURATION * rate))
    out = []
    for trial in trials:
        warped = warp_onto(reference / scale, trial / scale, keys, stride) * scale
        where = np.linspace(0.0, len(warped) - 1, samples)
        out.append(np.stack([np.interp(where, np.arange(len(warped)), warped[:, c]) for c in range(warped.shape[1])], axis=1))
    return np.stack(out)


def generate(hand: RigHand, seed: int = 0, trials: int = TRIALS, grasps: tuple[str, ...] | None = None) -> ReachToGraspSet:
    """The data set of ``hand``: ``trials`` aligned demonstrations of each of its grasp types (or of ``grasps``)."""
    rng = np.random.default_rng([seed, 31])
    types = [g for g in GRASP_TYPES[hand] if grasps is None or g.name in grasps]
    data = []
    for grasp in types:
        raw = [demonstration(hand, grasp, final_posture(hand, grasp, rng), rng) for _ in range(trials)]
        data.append(_align(raw, RATE))
    return ReachToGraspSet(hand, HAND_JOINTS[hand], tuple(g.name for g in types), np.stack(data), RATE, seed)


def main(argv: list[str] | None = None) -> None:
    """The command line: generate one hand's set and write it."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("hand", choices=sorted(GRASP_TYPES))
    parser.add_argument("out", type=Path)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    data = generate(args.hand, args.seed)
    data.save(args.out)
    print(f"{args.out}: {data.trajectories.shape[0]} grasp types × {data.trajectories.shape[1]} trials × "
          f"{data.trajectories.shape[2]} samples × {data.trajectories.shape[3]} joints")


if __name__ == "__main__":
    main()

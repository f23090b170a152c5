"""Cost of the shared-autonomy loop of thesis ch. 5 per tick: the incremental phase update against the thesis's
windowed posterior decoding, and the whole 1 kHz loop on one core.

* **incremental**: :class:`~tactree.perception.phase_gain.PhaseGain` (one forward step, the Eq. 5.9 filter and
  λ of Eq. 5.3) per finger per tick; alone, and for the hand's fingers stepped together.
* **windowed**: hmmlearn's posterior decoding of the last 100 observations every tick (the thesis's method), the
  last row then filtered and weighted the same way.
* **loop at 1 kHz**: per sEMG sample, the processing chain of §5.4.1 (notch, high-pass, 200 ms RMS), intent and
  deadband (Eq. 5.11–5.12), the phase gains of every finger and the synergy command Q̇ = Λ S_G σ_db (Eq. 5.7); the
  headroom is the 1 ms budget over its cost.

Devices: the AR10 (3 sensorized fingers, 3-axis force: D = 3) and the gripper (2 pads of 5 × 5 taxels: D = 25),
3-state models. Timing does not depend on the parameters' values, so the models are drawn at random with valid
structure and the observations are sampled from them. Variants alternate within each repeat; medians of the
repeats are reported, and ratios are taken within one run.

    .venv/bin/python bench/phase_update.py [--ticks 2000] [--repeats 15] [--json OUT.json]
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from pathlib import Path

import numpy as np

from tactree.perception.muscle_synergy import MuscleSynergy, deadband
from tactree.perception.phase_gain import PhaseGain, ProbabilityFilter, evenly_spaced_gains
from tactree.perception.phase_hmm import PhaseModel, sequential_topology
from tactree.perception.semg import EmgProcessor

WINDOW = 100
DEVICES = {"ar10": (3, 3), "gripper": (2, 25)}
"""Device: (sensorized fingers, observation dimension)."""
STATES = 3
JOINTS = 2
"""Joints per finger (AR10: 2)."""


def random_model(rng: np.random.Generator, features: int) -> PhaseModel:
    """A valid sequential phase model with random emissions."""
    topology = sequential_topology(STATES)
    transmat = np.where(topology, rng.uniform(0.1, 1.0, (STATES, STATES)), 0.0)
    factors = rng.normal(size=(STATES, features, features)) * 0.3
    covars = factors @ factors.transpose(0, 2, 1) + 0.1 * np.eye(features)
    return PhaseModel(np.eye(STATES)[0], transmat / transmat.sum(axis=1, keepdims=True),
                      np.cumsum(rng.uniform(0.5, 1.5, (STATES, features)), axis=0), covars)


def per_call(fn, calls: int) -> float:
    """Seconds per call of ``fn(i)`` over ``calls`` calls."""
    start = time.perf_counter()
    for i in range(calls):
        fn(i)
    return (time.perf_counter() - start) / calls


def measure(device: str, ticks: int, rng: np.random.Generator) -> dict[str, float]:
    fingers, features = DEVICES[device]
    models = [random_model(rng, features) for _ in range(fingers)]
    observations = np.stack([m.hmm.sample(ticks + WINDOW, random_state=int(rng.integers(1 << 30)))[0] for m in models], axis=1)
    gains = evenly_spaced_gains(0.1, 2.0, STATES)

    one = PhaseGain(models[0], gains, alpha=0.3)
    hand = PhaseGain(models, gains, alpha=0.3)
    smoothing = ProbabilityFilter(0.3)

    def windowed(i: int) -> None:
        p = models[0].window_posteriors(observations[i : i + WINDOW, 0])[-1]
        float(np.dot(smoothing.update(p), gains))

    synergy = MuscleSynergy(rng.uniform(0.05, 0.8, (8, 2)), 1.0, 0.0)
    emg = EmgProcessor()
    raw = rng.normal(size=(ticks, 1, 8))
    s_g = rng.uniform(0.5, 1.5, (fingers, JOINTS))

    def loop(i: int) -> None:
        rms = emg.process(raw[i])[-1]
        sigma_db = deadband(synergy.intent(rms), -0.05, 0.05)
        lam = hand.update(observations[i + WINDOW])
        lam[:, None] * s_g * sigma_db  # Q̇ = Λ S_G σ_db (Eq. 5.7)

    return {
        "incremental_one_finger_us": per_call(lambda i: one.update(observations[i, 0]), ticks) * 1e6,
        "incremental_per_finger_together_us": per_call(lambda i: hand.update(observations[i]), ticks) * 1e6 / fingers,
        "windowed_one_finger_us": per_call(windowed, ticks // 4) * 1e6,
        "loop_per_sample_us": per_call(loop, ticks) * 1e6,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--ticks", type=int, default=2000)
    parser.add_argument("--repeats", type=int, default=15)
    parser.add_argument("--json", type=Path)
    args = parser.parse_args()
    rng = np.random.default_rng(0)
    runs: dict[str, list[dict[str, float]]] = {d: [] for d in DEVICES}
    for _ in range(args.repeats):
        for device in DEVICES:
            runs[device].append(measure(device, args.ticks, rng))
    result = {}
    print(f"medians of {args.repeats} repeats, {args.ticks} ticks each")
    print(f"{'device':8} {'one finger':>11} {'per finger, together':>21} {'windowed (100)':>15} {'ratio':>7} {'ratio, together':>16} "
          f"{'1 kHz loop':>11} {'headroom':>9}")
    for device, rows in runs.items():
        med = {k: statistics.median(r[k] for r in rows) for k in rows[0]}
        med["ratio_one_finger"] = med["windowed_one_finger_us"] / med["incremental_one_finger_us"]
        med["ratio_together"] = med["windowed_one_finger_us"] / med["incremental_per_finger_together_us"]
        med["loop_headroom"] = 1000.0 / med["loop_per_sample_us"]
        result[device] = med
        print(f"{device:8} {med['incremental_one_finger_us']:9.1f}µs {med['incremental_per_finger_together_us']:19.1f}µs "
              f"{med['windowed_one_finger_us']:13.1f}µs {med['ratio_one_finger']:6.1f}× {med['ratio_together']:15.1f}× "
              f"{med['loop_per_sample_us']:9.1f}µs {med['loop_headroom']:8.1f}×")
    if args.json:
        args.json.write_text(json.dumps(result, indent=1) + "\n")


if __name__ == "__main__":
    main()

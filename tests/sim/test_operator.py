"""The simulated operator: subjects differ, the calibration protocol yields an intent decoder that reads their
openings and closings, they react to the vibration only after their delay, and, closing the loop through the whole
intent chain (raw sEMG → RMS → NMF synergy → σ_db) on a toy spring plant, they bring a grip force into a band and
hold it there by feel alone."""

from __future__ import annotations

import numpy as np
import pytest

from tactree.perception.intent_decoder import IntentDecoder
from tactree.perception.muscle_synergy import calibrate
from tactree.perception.semg import EmgProcessor
from tactree.perception.vibrotactile import BandEncoding, BandHold, pwm_on
from tactree.sim.operator import SimulatedOperator, Subject, draw_subjects

TICK = 0.02
SUBJECTS = draw_subjects(10, seed=0)


def calibrated(subject: Subject, seed: int) -> tuple[SimulatedOperator, IntentDecoder]:
    operator = SimulatedOperator(subject, np.random.default_rng(seed))
    raw, cues = operator.calibration()
    return operator, IntentDecoder.calibrated(raw, cues)


def test_subjects_differ_and_are_drawn_reproducibly() -> None:
    again = draw_subjects(10, seed=0)
    assert [s.delay for s in again] == [s.delay for s in SUBJECTS]
    np.testing.assert_array_equal(again[3].armband.mixing, SUBJECTS[3].armband.mixing)
    assert len({round(s.delay, 6) for s in SUBJECTS}) == 10
    assert len({round(float(s.armband.mixing[0, 0]), 6) for s in SUBJECTS}) == 10
    assert draw_subjects(1, seed=1)[0].delay != SUBJECTS[0].delay


@pytest.mark.parametrize("subject", SUBJECTS[:4], ids=lambda s: f"subject{s.index}")
def test_each_calibration_reads_the_subjects_openings_and_closings(subject: Subject) -> None:
    operator = SimulatedOperator(subject, np.random.default_rng(1))
    raw, cues = operator.calibration()
    assert raw.shape == (cues.size, 8)
    rms = EmgProcessor().process(raw)
    sigma = calibrate(rms, cues).intent(rms)
    settled = np.arange(cues.size) % 2000 > 1000  # the second half of each 2 s cue, once the subject has answered
    assert np.median(sigma[settled & (cues == "open")]) > 0.3
    assert np.median(sigma[settled & (cues == "close")]) < -0.3
    assert abs(np.median(sigma[settled & (cues == "rest")])) < 0.1


def test_the_operator_answers_the_under_motor_after_their_delay_and_relaxes_in_silence() -> None:
    subject = SUBJECTS[0]
    operator = SimulatedOperator(subject, np.random.default_rng(2))
    commands, t = [], 0.0
    while t < 3.0:
        operator.emg(TICK, [pwm_on(0.8, t), False])
        commands.append(operator.command)
        t += TICK
    first = (next(i for i, c in enumerate(commands) if c < 0) + 1) * TICK  # the command of tick i is decided at its end
    assert subject.delay <= first <= subject.delay + 0.5
    assert commands[-1] <= -subject.min_intent
    for _ in range(int((subject.delay + 1.5) / TICK)):
        operator.emg(TICK, [False, False])
    assert operator.command == 0.0


def regulate(subject: Subject, target: float, seconds: float = 40.0) -> float | None:
    """Close a toy spring hand (closure q ∈ [0, 1], touch at 0.4, 5 N per unit of closure past it) through the whole
    intent chain until the force has stayed in ``target ± 0.1`` for 5 s; the time taken, or ``None``."""
    operator, decoder = calibrated(subject, subject.index)
    band = BandEncoding(target)
    held = BandHold(band, 5.0)
    q, t = 0.0, 0.0
    while t < seconds:
        force = 5.0 * max(q - 0.4, 0.0)
        under, over = band.duties(force)
        sigma_db = decoder.update(operator.emg(TICK, [pwm_on(under, t), pwm_on(over, t)]), t)
        q = float(np.clip(q - 2.0 * sigma_db * TICK, 0.0, 1.0))  # σ < 0 closes
        t += TICK
        if held.update(force, t):
            return t
    return None


def test_operators_reach_and_hold_a_grip_force_band_by_feel_alone() -> None:
    times = [regulate(s, 1.5) for s in SUBJECTS]
    done = [t for t in times if t is not None]
    assert len(done) >= 7, times
    assert min(done) > 5.0

"""The intent-estimation block of Fig. 5.1: raw sEMG → RMS envelope → σ (Eq. 5.11) → σ_db (Eq. 5.12), online.

It also watches the stream: a tick that brings no sample for longer than ``dropout`` (a wireless armband that
stalls), or a block with non-finite samples, makes the intent zero, so the hand holds its pose, and is counted so
the run can report it.
"""

from __future__ import annotations

import numpy as np

from tactree.perception.muscle_synergy import MuscleSynergy, calibrate, deadband
from tactree.perception.semg import EmgChain, EmgProcessor

__all__ = ["IntentDecoder", "DEADBAND"]

DEADBAND = (-0.05, 0.05)
"""Default deadband thresholds (σ̄_inf, σ̄_sup) of Eq. 5.12: a tenth of σ's ±0.5 range. The thesis leaves them to
the user's preference and gives no values."""


class IntentDecoder:
    """Online σ_db from raw sEMG blocks for a calibrated :class:`MuscleSynergy`."""

    @classmethod
    def calibrated(cls, raw: np.ndarray, cues: np.ndarray) -> IntentDecoder:
        """The decoder of an operator's cued calibration recording (§5.4.1): raw sEMG [mV] and the cue at each sample."""
        return cls(calibrate(EmgProcessor().process(raw), cues))

    def __init__(self, synergy: MuscleSynergy, *, lower: float = DEADBAND[0], upper: float = DEADBAND[1],
                 chain: EmgChain | None = None, dropout: float = 0.1) -> None:
        deadband(0.0, lower, upper)  # validates the thresholds
        self.synergy = synergy
        self.lower, self.upper = lower, upper
        self.dropout = dropout
        self.processor = EmgProcessor(synergy.channels, chain)
        self.sigma = 0.0
        """σ after the last block (Eq. 5.11)."""
        self.sigma_db = 0.0
        """σ_db after the last block (Eq. 5.12); zero while the stream is out."""
        self.dropped = False
        """Whether the stream is out now."""
        self.dropouts = 0
        """How many times the stream went out."""
        self._last_sample: float | None = None

    def update(self, raw: np.ndarray, now: float) -> float:
        """Feed the samples that arrived by run time ``now`` [s], shape (n, channels); returns σ_db."""
        block = np.asarray(raw, dtype=float)
        if self._last_sample is None:
            self._last_sample = now  # the stream is watched from the first call on
        good = block.ndim == 2 and block.shape[1] == self.synergy.channels and bool(np.all(np.isfinite(block)))
        if good and block.shape[0] > 0:
            self._last_sample = now
            envelope = self.processor.process(block)[-1]
            self.sigma = float(self.synergy.intent(envelope))
            self.sigma_db = float(deadband(self.sigma, self.lower, self.upper))
            self.dropped = False
            return self.sigma_db
        stalled = not good or now - self._last_sample > self.dropout
        if stalled:
            if not self.dropped:
                self.dropouts += 1
            self.dropped = True
            self.sigma_db = 0.0
        return self.sigma_db

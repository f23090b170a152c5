"""The shared-autonomy gain of one finger from its phase posteriors (thesis §5.3.1 and §5.3.3, Eq. 5.3–5.6 and 5.9;
§6.2.3, Eq. 6.8).

λ(t) = Σ_j k_j p_j(t) (Eq. 5.3) over the posteriors p_j, smoothed first by the first-order filter of Eq. 5.9. The
posteriors sum to one, so λ is a convex combination of the k_j and stays in [k_min, k_max] whatever the tactile
data do. The gains are designed from the hardware: k_max matches the robot's closure time to the human's
(Eq. 5.4–5.5), k_min is the largest gain whose first-contact force peak stays under the sensor's threshold
(Eq. 5.6), and the states in between get evenly spaced gains, from k_max in the first state (free motion) down to
k_min in the last (full contact).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from tactree.perception.phase_hmm import ForwardFilter, PhaseModel

__all__ = ["evenly_spaced_gains", "ProbabilityFilter", "PhaseGain",
           "k_max_for_closure_time", "k_min_for_touch"]


def evenly_spaced_gains(k_min: float, k_max: float, n_states: int) -> np.ndarray:
    """k_1 = k_max … k_N = k_min, evenly spaced (§5.3.1)."""
    if not 0 < k_min <= k_max:
        raise ValueError(f"gains need 0 < k_min ≤ k_max, got k_min={k_min}, k_max={k_max}")
    if n_states < 1:
        raise ValueError("gains need at least one state")
    return np.linspace(k_max, k_min, n_states) if n_states > 1 else np.array([k_max])


class ProbabilityFilter:
    """p_filt(n) = α p(n) + (1 − α) p_filt(n − 1) (Eq. 5.9); the first sample passes unchanged."""

    def __init__(self, alpha: float) -> None:
        if not 0 < alpha <= 1:
            raise ValueError(f"the filter coefficient α must lie in (0, 1], got {alpha}")
        self.alpha = alpha
        self.value: np.ndarray | None = None

    @classmethod
    def with_cutoff(cls, cutoff: float, rate: float) -> ProbabilityFilter:
        """The filter whose −3 dB point is near ``cutoff`` [Hz] at ``rate`` [Hz] (α = 1 − exp(−2π f_c / f_s))."""
        return cls(float(1 - np.exp(-2 * np.pi * cutoff / rate)))

    def reset(self) -> None:
        self.value = None

    def update(self, p: np.ndarray) -> np.ndarray:
        """Filter one probability vector; the result (the filter's own array: copy it to keep it) still sums to one."""
        if self.value is None:
            self.value = np.array(p, dtype=float)
        else:
            self.value += self.alpha * (np.asarray(p) - self.value)  # the same recursion, in place
        return self.value


class PhaseGain:
    """A finger's loop from tactile observation to λ: forward filter → probability filter → Eq. 5.3.

    Given one model per finger (all of one shape), it runs the fingers together and :meth:`update` takes one
    observation per finger (K, D) and returns the K gains; ``gains`` is then one row for all fingers or one per finger.
    """

    def __init__(self, models: PhaseModel | Sequence[PhaseModel], gains: Sequence[float] | np.ndarray, alpha: float = 1.0,
                 steps: int = 1) -> None:
        self.forward = ForwardFilter(models, steps)
        k = np.asarray(gains, dtype=float)
        fingers = len(self.forward.models)
        if k.shape not in ((self.forward.n_states,), (fingers, self.forward.n_states)):
            raise ValueError(f"{k.shape[-1] if k.ndim else 1} gains for a model of {self.forward.n_states} states")
        if np.any(k <= 0):
            raise ValueError(f"gains must be positive, got {k.tolist()}")
        self._single = isinstance(models, PhaseModel)
        self.gains = np.broadcast_to(k, (fingers, self.forward.n_states)).copy()
        self.smoothing = ProbabilityFilter(alpha)
        self.reset()

    def reset(self) -> None:
        """A new grasp: forget the posteriors; λ is k_1 until the first observation."""
        self.forward.reset()
        self.smoothing.reset()
        self._gain = self.gains[:, 0].copy()

    @property
    def gain(self) -> float | np.ndarray:
        """λ after the last observation: a float for one finger, (K,) for K."""
        return float(self._gain[0]) if self._single else self._gain.copy()

    def update(self, observations: np.ndarray) -> float | np.ndarray:
        """Fold in one tactile observation per finger and return λ (Eq. 5.3 over the filtered posteriors, Eq. 5.9)."""
        p = self.smoothing.update(self.forward.update(observations))
        if self._single:
            self._gain[0] = np.dot(p, self.gains[0])
            return float(self._gain[0])
        self._gain = np.einsum("kn,kn->k", p, self.gains)
        return self._gain


def k_max_for_closure_time(closure_time: float, sigma_max: float, travel: float = 1.0, synergy: float = 1.0) -> float:
    """k_max = 2Δq / (S_G σ_max T_h) (Eq. 5.5): under a ramp intent from 0 to σ_max over the human's closure time
    T_h [s], the fingers cover their travel Δq in the same time. ``travel`` and ``synergy`` are in joint units."""
    if closure_time <= 0 or sigma_max <= 0 or travel <= 0 or synergy <= 0:
        raise ValueError("closure time, σ_max, travel and synergy must be positive")
    return 2 * travel / (synergy * sigma_max * closure_time)


def k_min_for_touch(gains: Sequence[float], peak_forces: Sequence[float], threshold: float) -> float:
    """k_min = max{k | f_peak(k) ≤ f_th} (Eq. 5.6) over closures measured at ``gains`` with first-contact peaks
    ``peak_forces``; raises :class:`ValueError` when every measured gain exceeds the threshold."""
    k, f = np.asarray(gains, dtype=float), np.asarray(peak_forces, dtype=float)
    if k.shape != f.shape or k.size == 0:
        raise ValueError("one peak force per measured gain")
    under = k[f <= threshold]
    if under.size == 0:
        raise ValueError(f"every measured gain gives a first-contact peak over {threshold}: measure lower gains")
    return float(under.max())

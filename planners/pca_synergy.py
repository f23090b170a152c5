"""Postural synergies as principal components (Santello et al. 1998): the linear baseline of thesis ch. 7.

A hand posture y ∈ R^D (joint angles [rad]) is coded by its first q principal components, x = (y − μ) Cᵀ, and
rebuilt as ŷ = μ + x C, with C the (q, D) matrix of orthonormal principal directions of the centred training data.
The data are centred but not standardised: the joint angles share one unit, so a joint that moves more should weigh
more. The non-linear codec it is compared with is the back-constrained GP-LVM of :mod:`tactree.planners.gplvm`
(Eq. 7.1–7.5); both share the encode / decode / reconstruct interface and the ``to_arrays`` file layout.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

__all__ = ["PcaSynergy", "fit_pca", "checked_samples"]


@dataclass(frozen=True)
class PcaSynergy:
    """Postural synergies as principal components (Santello et al. 1998): the linear baseline of ch. 7."""

    mean: np.ndarray
    """(D,) the training data's mean."""
    components: np.ndarray
    """(q, D) orthonormal principal directions, by decreasing variance."""
    explained: np.ndarray
    """(q,) the share of the training variance each component explains."""

    @property
    def latent_dim(self) -> int:
        """q, the number of synergies."""
        return int(self.components.shape[0])

    def encode(self, y: np.ndarray) -> np.ndarray:
        """(T, D) postures → (T, q) synergy coordinates."""
        return (np.asarray(y, dtype=float) - self.mean) @ self.components.T

    def decode(self, x: np.ndarray) -> np.ndarray:
        """(T, q) synergy coordinates → (T, D) postures."""
        return self.mean + np.asarray(x, dtype=float) @ self.components

    def reconstruct(self, y: np.ndarray) -> np.ndarray:
        """The projection of postures onto the synergy subspace, decode(encode(y))."""
        return self.decode(self.encode(y))

    def to_arrays(self, prefix: str) -> dict[str, np.ndarray]:
        """A flat dict of arrays for :func:`numpy.savez`, keys ``f"{prefix}.{field}"``."""
        return {f"{prefix}.mean": self.mean, f"{prefix}.components": self.components, f"{prefix}.explained": self.explained}

    @classmethod
    def from_arrays(cls, arrays: Mapping[str, np.ndarray], prefix: str) -> PcaSynergy:
        """The inverse of :meth:`to_arrays`."""
        return cls(np.asarray(arrays[f"{prefix}.mean"], dtype=float), np.asarray(arrays[f"{prefix}.components"], dtype=float),
                   np.asarray(arrays[f"{prefix}.explained"], dtype=float))


def checked_samples(y: np.ndarray, latent_dim: int) -> np.ndarray:
    """``y`` as an (N, D) float array for a codec of ``latent_dim`` ≤ D dimensions, or the ``ValueError`` saying why
    not."""
    y = np.asarray(y, dtype=float)
    if y.ndim != 2:
        raise ValueError(f"y must be (N, D), got shape {y.shape}")
    if not 1 <= latent_dim <= y.shape[1]:
        raise ValueError(f"latent_dim must be in 1..{y.shape[1]}, got {latent_dim}")
    return y


def fit_pca(y: np.ndarray, latent_dim: int) -> PcaSynergy:
    """The first ``latent_dim`` principal components of the (N, D) samples ``y``, by SVD of the centred data."""
    y = checked_samples(y, latent_dim)
    n = len(y)
    if n < max(2, latent_dim):
        raise ValueError(f"PCA with {latent_dim} components needs at least {max(2, latent_dim)} samples, got {n}")
    mean = y.mean(axis=0)
    _, s, vt = np.linalg.svd(y - mean, full_matrices=False)
    variance = s**2
    total = variance.sum()
    explained = variance[:latent_dim] / total if total > 0 else np.zeros(latent_dim)
    return PcaSynergy(mean, vt[:latent_dim].copy(), explained)

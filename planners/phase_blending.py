"""Phase-aware blending of local reconstructions (thesis §7.3.4, Eq. 7.6–7.9).

Each local codec rebuilds the whole trajectory, accurately only where its HMM state rules. The blend weights are the
HMM's state posteriors γ_{t,n} (Eq. 7.6), smoothed in time by a normalised discrete Gaussian g_σ of radius r with the
boundary samples repeated (Eq. 7.7), and renormalised per time step with a small ε (Eq. 7.8); the blended trajectory
is ŷ_t = Σ_n w_{t,n} ŷ_{t,n} (Eq. 7.9). The thesis gives neither σ nor r nor ε: :data:`SIGMA` (0.1 s at 100 Hz),
:data:`RADIUS` = 3σ and :data:`EPSILON` are ours.
"""

from __future__ import annotations

import numpy as np

__all__ = ["smoothed_weights", "blend", "gaussian_kernel", "SIGMA", "RADIUS", "EPSILON"]

SIGMA = 10.0
"""σ of the temporal smoothing [samples]: 0.1 s at 100 Hz, spreading a phase change over about a quarter second."""
RADIUS = 30
"""r, the kernel's radius [samples] (3σ)."""
EPSILON = 1e-9
"""ε of Eq. 7.8."""


def gaussian_kernel(sigma: float, radius: int) -> np.ndarray:
    """g_σ[k], k = −r … r, normalised to sum to one."""
    k = np.arange(-radius, radius + 1, dtype=float)
    g = np.exp(-0.5 * (k / sigma) ** 2) if sigma > 0 else (k == 0).astype(float)
    return g / g.sum()


def smoothed_weights(posteriors: np.ndarray, sigma: float = SIGMA, radius: int = RADIUS, epsilon: float = EPSILON) -> np.ndarray:
    """The blend weights w_{t,n} of the posteriors γ_{t,n}, shape (T, N): each column convolved with g_σ, the ends
    padded with their boundary values (Eq. 7.7), then each row renormalised (Eq. 7.8)."""
    gamma = np.asarray(posteriors, dtype=float)
    if gamma.ndim != 2:
        raise ValueError(f"posteriors must be (T, N), got shape {gamma.shape}")
    g = gaussian_kernel(sigma, radius)
    padded = np.pad(gamma, ((radius, radius), (0, 0)), mode="edge")
    smooth = np.stack([np.convolve(padded[:, n], g, mode="valid") for n in range(gamma.shape[1])], axis=1)
    return smooth / (smooth.sum(axis=1, keepdims=True) + epsilon)


def blend(local: np.ndarray, weights: np.ndarray) -> np.ndarray:
    """ŷ_t = Σ_n w_{t,n} ŷ_{t,n} (Eq. 7.9): ``local`` (N, T, D), ``weights`` (T, N) → (T, D)."""
    local, weights = np.asarray(local, dtype=float), np.asarray(weights, dtype=float)
    if local.shape[:2] != (weights.shape[1], weights.shape[0]):
        raise ValueError(f"{local.shape[0]} local trajectories of {local.shape[1]} samples do not match weights of shape {weights.shape}")
    return np.einsum("tn,ntd->td", weights, local)

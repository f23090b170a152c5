"""A back-constrained Gaussian-process latent variable model of hand postures (thesis ch. 7, Eq. 7.1–7.5): the
non-linear synergy codec, trained in torch and evaluated in numpy.

Each (standardised) posture y_i ∈ R^D is the image of a latent point x_i ∈ R^q under a smooth map plus noise,

    y_i = f(x_i) + ε,  ε ~ N(0, σ² I)                                   (7.1)

with an independent zero-mean GP prior on every output dimension, f ~ GP(0, k) (7.2), and the RBF kernel

    k(x_i, x_j) = σ_r² exp(−γ/2 ‖x_i − x_j‖²).                          (7.3)

Integrating f out gives the marginal likelihood P(Y | X, θ) = Π_d N(y^(d) | 0, K + σ² I) (7.4), whose negative
logarithm (:func:`negative_log_likelihood`) is minimised by gradient descent from PCA-derived latent coordinates.
The back-constraint (7.5) makes the latent points a function of the data, x_i = g_w(y_i), with g_w an MLP with two
tanh hidden layers whose weights are learned jointly with θ = (σ_r², γ, σ²); X is then never a free parameter, and
the MLP is the encoder that maps new postures into the latent space, while the GP posterior mean k(x, X)(K + σ² I)⁻¹Y
is the decoder.

Why the pieces are as they are:

* The N samples (tens of thousands of trajectory points) are reduced to an *active set* of M rows chosen by
  farthest-point sampling (:func:`farthest_points`), so the sparse parts of the trajectories are covered as well as
  the dense ones and one Cholesky factorisation costs O(M³) per step rather than O(N³).
* Torch (float64, for a stable Cholesky) is used only in :func:`fit_gplvm`, on one thread so the recorded training
  time is that of one core; the trained :class:`Gplvm` holds numpy arrays only, so planners decode without torch.
* The noise variance is parametrised as σ² = σ²_floor + exp(s): the floor (:data:`NOISE_FLOOR`) is the Cholesky's
  jitter and keeps the model from collapsing onto exact interpolation.
"""

from __future__ import annotations

import json
import math
import time
from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from scipy.linalg import cho_factor, cho_solve

from tactree.planners.pca_synergy import checked_samples

if TYPE_CHECKING:
    import torch

__all__ = ["Gplvm", "fit_gplvm", "negative_log_likelihood", "farthest_points", "NOISE_FLOOR"]

NOISE_FLOOR = 1e-6
"""The least noise variance σ² (standardised units), also the jitter that keeps K + σ² I positive definite."""
SCALE_FLOOR = 1e-6
"""The least standard deviation used to standardise (data that never move stay finite)."""
INITIAL_NOISE = 1e-2
"""σ² at the start of training, in standardised units (1 % of the joints' mean variance)."""
LEARNING_RATE = 1e-2
"""Adam's step size, for both the MLP pre-training and the likelihood optimisation."""
PRETRAIN_STEPS = 200
"""Adam steps that fit the encoder to its regression target (the PCA coordinates, or the free latent points)."""
MAPPING_STEPS = 1000
"""Adam steps that fit the encoder to the optimised free latent points (without the back-constraint): a less smooth
target than the PCA coordinates, so it needs more steps to be met."""
WEIGHT_NAMES = ("w1", "b1", "w2", "b2", "w3", "b3")
"""The encoder's arrays, in the order of :attr:`Gplvm.weights`."""


def _encoder(z: np.ndarray, weights: tuple[np.ndarray, ...]) -> np.ndarray:
    """The back-constraint g_w (Eq. 7.5) in numpy: linear ∘ tanh ∘ linear ∘ tanh ∘ linear."""
    w1, b1, w2, b2, w3, b3 = weights
    hidden = np.tanh(z @ w1 + b1)
    hidden = np.tanh(hidden @ w2 + b2)
    return hidden @ w3 + b3


def _rbf(a: np.ndarray, b: np.ndarray, signal: float, gamma: float) -> np.ndarray:
    """The kernel matrix k(a_i, b_j) of Eq. 7.3 (squared distances by expansion, clipped at 0 against round-off)."""
    squared = (a * a).sum(axis=1)[:, None] + (b * b).sum(axis=1)[None, :] - 2.0 * a @ b.T
    return signal * np.exp(-0.5 * gamma * np.maximum(squared, 0.0))


@dataclass(frozen=True)
class Gplvm:
    """A trained back-constrained GP-LVM, evaluated in numpy (no torch needed at inference)."""

    mean: np.ndarray
    """(D,) the training data's mean, subtracted before fitting (the GP prior is zero-mean)."""
    scale: np.ndarray
    """(D,) what standardises Y: the root of the joints' mean variance, the same for every joint (they share a unit),
    floored at :data:`SCALE_FLOOR`."""
    active: np.ndarray
    """(M, D) the standardised active-set observations the GP conditions on."""
    latent: np.ndarray
    """(M, q) their latent points, the encoder applied to :attr:`active`."""
    alpha: np.ndarray
    """(M, D) (K + σ² I)⁻¹ Y_active, the weights of the posterior mean."""
    signal: float
    """σ_r², the kernel's signal variance (standardised units)."""
    gamma: float
    """γ, the kernel's inverse squared length scale."""
    noise: float
    """σ², the observation noise variance (standardised units)."""
    weights: tuple[np.ndarray, ...]
    """The encoder MLP: W1 (D, H), b1 (H,), W2 (H, H), b2 (H,), W3 (H, q), b3 (q,)."""
    info: dict[str, Any]
    """Training record: ``seconds`` (wall time), ``iterations``, ``nll`` and ``nll_initial`` (per active point),
    ``active`` (M), ``samples`` (N), ``back_constrained``, ``hidden``, ``seed``."""

    @property
    def latent_dim(self) -> int:
        """q, the dimension of the latent space."""
        return int(self.latent.shape[1])

    def encode(self, y: np.ndarray) -> np.ndarray:
        """(T, D) raw joint angles → (T, q) latent points: standardise, then the back-constraint MLP."""
        y = np.asarray(y, dtype=float)
        if y.ndim != 2 or y.shape[1] != self.mean.shape[0]:
            raise ValueError(f"y must be (T, {self.mean.shape[0]}), got shape {y.shape}")
        return _encoder((y - self.mean) / self.scale, self.weights)

    def decode(self, x: np.ndarray) -> np.ndarray:
        """(T, q) latent points → (T, D) joint angles: the GP posterior mean k(x, X) α, un-standardised."""
        x = np.asarray(x, dtype=float)
        if x.ndim != 2 or x.shape[1] != self.latent_dim:
            raise ValueError(f"x must be (T, {self.latent_dim}), got shape {x.shape}")
        return _rbf(x, self.latent, self.signal, self.gamma) @ self.alpha * self.scale + self.mean

    def reconstruct(self, y: np.ndarray) -> np.ndarray:
        """The postures as the codec rebuilds them, decode(encode(y))."""
        return self.decode(self.encode(y))

    def to_arrays(self, prefix: str) -> dict[str, np.ndarray]:
        """A flat dict of arrays for :func:`numpy.savez`, keys ``f"{prefix}.{field}"``: scalars as 0-d arrays, the
        encoder as ``w1`` … ``b3`` and ``info`` as a 0-d JSON string (so loading needs no pickle)."""
        arrays = {f"{prefix}.{name}": getattr(self, name) for name in ("mean", "scale", "active", "latent", "alpha")}
        arrays |= {f"{prefix}.{name}": np.array(getattr(self, name)) for name in ("signal", "gamma", "noise")}
        arrays |= {f"{prefix}.{name}": w for name, w in zip(WEIGHT_NAMES, self.weights, strict=True)}
        arrays[f"{prefix}.info"] = np.array(json.dumps(self.info))
        return arrays

    @classmethod
    def from_arrays(cls, arrays: Mapping[str, np.ndarray], prefix: str) -> Gplvm:
        """The inverse of :meth:`to_arrays`."""
        def get(name: str) -> np.ndarray:
            return np.asarray(arrays[f"{prefix}.{name}"], dtype=float)

        return cls(mean=get("mean"), scale=get("scale"), active=get("active"), latent=get("latent"), alpha=get("alpha"),
                   signal=float(get("signal")), gamma=float(get("gamma")), noise=float(get("noise")),
                   weights=tuple(get(name) for name in WEIGHT_NAMES), info=json.loads(str(arrays[f"{prefix}.info"])))


def negative_log_likelihood(latent: torch.Tensor, y: torch.Tensor, signal: torch.Tensor, gamma: torch.Tensor,
                            noise: torch.Tensor) -> torch.Tensor:
    """Eq. 7.4's −log P(Y | X, θ) = D/2 log|K + σ²I| + 1/2 tr((K + σ²I)⁻¹ Y Yᵀ) + N D/2 log 2π, via Cholesky.

    ``latent`` is X (N, q), ``y`` is Y (N, D); the three hyperparameters are scalar tensors (σ_r², γ, σ²).
    Differentiable in all of its arguments."""
    import torch

    n, d = y.shape
    difference = latent[:, None, :] - latent[None, :, :]
    covariance = signal * torch.exp(-0.5 * gamma * (difference * difference).sum(-1))
    covariance = covariance + noise * torch.eye(n, dtype=y.dtype)
    cholesky = torch.linalg.cholesky(covariance)
    solved = torch.cholesky_solve(y, cholesky)
    # log|K + σ²I| = 2 Σ log L_ii, and tr((K + σ²I)⁻¹ Y Yᵀ) = Σ Y ∘ (K + σ²I)⁻¹ Y.
    return d * torch.log(torch.diagonal(cholesky)).sum() + 0.5 * (y * solved).sum() + 0.5 * n * d * math.log(2 * math.pi)


def farthest_points(z: np.ndarray, count: int, seed: int = 0) -> np.ndarray:
    """Indices of ``count`` rows of ``z`` chosen by farthest-point sampling from a seeded random start: each next row
    is the one farthest from all chosen so far, so sparse regions are covered as well as dense ones. O(N·count)."""
    n = len(z)
    if not 1 <= count <= n:
        raise ValueError(f"count must be in 1..{n}, got {count}")
    chosen = np.empty(count, dtype=int)
    chosen[0] = np.random.default_rng(seed).integers(n)
    distance = ((z - z[chosen[0]]) ** 2).sum(axis=1)
    distance[chosen[0]] = -np.inf  # never choose a row twice, even among duplicates
    for i in range(1, count):
        chosen[i] = int(np.argmax(distance))
        np.minimum(distance, ((z - z[chosen[i]]) ** 2).sum(axis=1), out=distance)
        distance[chosen[i]] = -np.inf
    return chosen


def fit_gplvm(y: np.ndarray, latent_dim: int, *, active: int = 500, hidden: int = 32, iterations: int = 400,
              back_constrained: bool = True, seed: int = 0) -> Gplvm:
    """Train a GP-LVM on the (N, D) samples ``y`` (joint angles [rad]) with a ``latent_dim``-dimensional latent space.

    The data are centred, scaled by one common factor (:attr:`Gplvm.scale`) and reduced to ``active`` rows by :func:`farthest_points`. The encoder MLP
    (``hidden`` units per tanh layer) is first fitted to the active rows' PCA coordinates; then the negative log
    marginal likelihood (Eq. 7.4) of the active set is minimised with Adam for ``iterations`` steps, over the MLP's
    weights and the log-hyperparameters (back-constrained, Eq. 7.5), or, with ``back_constrained=False``, over the
    latent points themselves, after which the MLP is fitted to map the active rows onto them. Either way the stored
    latent points are the encoder's image of the active rows and α is computed from them, so encode and decode agree.
    Runs torch on one thread; the wall time is ``info["seconds"]``."""
    y = checked_samples(y, latent_dim)
    n = len(y)
    if n <= latent_dim:
        raise ValueError(f"a {latent_dim}-D latent space needs more than {latent_dim} samples, got {n}")
    if active <= latent_dim:
        raise ValueError(f"the active set must have more than latent_dim = {latent_dim} rows, got {active}")
    if hidden < 1 or iterations < 0:
        raise ValueError(f"hidden must be ≥ 1 and iterations ≥ 0, got {hidden} and {iterations}")
    import torch

    threads = torch.get_num_threads()
    torch.set_num_threads(1)
    try:
        return _fit(y, latent_dim, min(active, n), hidden, iterations, back_constrained, seed)
    finally:
        torch.set_num_threads(threads)


def _fit(y: np.ndarray, q: int, m: int, hidden: int, iterations: int, back_constrained: bool, seed: int) -> Gplvm:
    """The body of :func:`fit_gplvm`, with its arguments checked and torch on one thread."""
    import torch

    start = time.perf_counter()
    n, d = y.shape
    mean = y.mean(axis=0)
    # one scale for every joint (the root mean variance): they share a unit, and a joint that hardly moves in this
    # part of the motion must stay small rather than have its noise blown up to the others' size
    scale = np.full(y.shape[1], max(float(np.sqrt(y.var(axis=0).mean())), SCALE_FLOOR))
    z = (y - mean) / scale
    rows = np.arange(n) if m == n else np.sort(farthest_points(z, m, seed))
    z_active = z[rows]

    # PCA of the active rows, scaled so the first coordinate has unit variance (a scale the tanh MLP reaches easily);
    # γ starts at 1 / median squared distance, so a typical pair of points is correlated by e^(−1/2).
    centred = z_active - z_active.mean(axis=0)
    _, _, vt = np.linalg.svd(centred, full_matrices=False)
    pca = centred @ vt[:q].T
    pca /= max(float(pca[:, 0].std()), SCALE_FLOOR)
    squared = ((pca[:, None, :] - pca[None, :, :]) ** 2).sum(-1)[np.triu_indices(m, 1)]
    gamma0 = 1.0 / max(float(np.median(squared)), SCALE_FLOOR)

    generator = torch.Generator().manual_seed(seed)
    f64 = torch.float64

    def layer(fan_in: int, fan_out: int) -> list[torch.Tensor]:
        weight = torch.randn(fan_in, fan_out, generator=generator, dtype=f64) / math.sqrt(fan_in)
        return [weight.requires_grad_(), torch.zeros(fan_out, dtype=f64, requires_grad=True)]

    weights = layer(d, hidden) + layer(hidden, hidden) + layer(hidden, q)

    def encoder(inputs: torch.Tensor) -> torch.Tensor:
        w1, b1, w2, b2, w3, b3 = weights
        return torch.tanh(torch.tanh(inputs @ w1 + b1) @ w2 + b2) @ w3 + b3

    def regress(inputs: torch.Tensor, target: torch.Tensor, steps: int) -> None:
        # Least squares by Adam: the encoder learns to output `target`.
        optimiser = torch.optim.Adam(weights, lr=LEARNING_RATE)
        for _ in range(steps):
            optimiser.zero_grad()
            loss = ((encoder(inputs) - target) ** 2).mean()
            loss.backward()
            optimiser.step()

    y_active = torch.from_numpy(z_active)
    pca_t = torch.from_numpy(pca)
    regress(y_active, pca_t, PRETRAIN_STEPS)

    # Log-parameters: σ_r² = 1 (the standardised joints' mean variance is one), γ as above, σ² = floor + e^s.
    log_signal = torch.zeros((), dtype=f64, requires_grad=True)
    log_gamma = torch.tensor(math.log(gamma0), dtype=f64, requires_grad=True)
    log_noise = torch.tensor(math.log(INITIAL_NOISE - NOISE_FLOOR), dtype=f64, requires_grad=True)
    hyper = [log_signal, log_gamma, log_noise]
    free_latent = None if back_constrained else pca_t.clone().requires_grad_()

    def objective() -> torch.Tensor:
        latent = encoder(y_active) if free_latent is None else free_latent
        return negative_log_likelihood(latent, y_active, log_signal.exp(), log_gamma.exp(), NOISE_FLOOR + log_noise.exp())

    with torch.no_grad():
        nll_initial = float(objective()) / m
    optimiser = torch.optim.Adam(hyper + (weights if free_latent is None else [free_latent]), lr=LEARNING_RATE)
    for _ in range(iterations):
        optimiser.zero_grad()
        loss = objective()
        loss.backward()
        optimiser.step()
    if free_latent is not None:
        regress(y_active, free_latent.detach(), MAPPING_STEPS)

    # The numpy model: latent points from the numpy encoder, so that encode(active rows) reproduces them exactly.
    arrays = tuple(w.detach().numpy().copy() for w in weights)
    signal, gamma = math.exp(log_signal.item()), math.exp(log_gamma.item())
    noise = NOISE_FLOOR + math.exp(log_noise.item())
    latent = _encoder(z_active, arrays)
    factor = cho_factor(_rbf(latent, latent, signal, gamma) + noise * np.eye(m), lower=True)
    alpha = cho_solve(factor, z_active)
    nll = d * np.log(np.diag(factor[0])).sum() + 0.5 * (z_active * alpha).sum() + 0.5 * m * d * math.log(2 * math.pi)
    info = {"seconds": time.perf_counter() - start, "iterations": iterations, "nll": float(nll) / m, "nll_initial": nll_initial,
            "active": m, "samples": n, "back_constrained": back_constrained, "hidden": hidden, "seed": seed}
    return Gplvm(mean=mean, scale=scale, active=z_active, latent=latent, alpha=alpha, signal=signal, gamma=gamma, noise=noise,
                 weights=arrays, info=info)

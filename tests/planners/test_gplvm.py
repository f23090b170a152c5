"""The synergy codecs of thesis ch. 7: the GP-LVM's negative log marginal likelihood (Eq. 7.4) against a direct
numpy / scipy computation, the back-constraint (Eq. 7.5) holding on the trained model, the GP-LVM beating PCA on a
non-linear manifold, interpolation at the training points, the file round trip of both codecs, and PCA's algebra."""

from __future__ import annotations

import io

import numpy as np
import pytest
import torch
from scipy.stats import multivariate_normal

from tactree.planners.gplvm import Gplvm, farthest_points, fit_gplvm, negative_log_likelihood
from tactree.planners.pca_synergy import PcaSynergy, fit_pca


def manifold(n: int = 200, seed: int = 0) -> np.ndarray:
    """A closed-form 1-D curve in 6-D (sines of one parameter at different frequencies and phases) plus 0.01 noise:
    far from any plane, so PCA at q ≤ 2 leaves a large residual."""
    rng = np.random.default_rng(seed)
    t = np.sort(rng.uniform(0.0, 1.0, n))
    frequencies = np.array([0.5, 0.8, 1.1, 1.4, 0.6, 1.0])
    phases = rng.uniform(0.0, 2 * np.pi, 6)
    return np.sin(2 * np.pi * np.outer(t, frequencies) + phases) + 0.01 * rng.normal(size=(n, 6))


def rms(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.sqrt(np.mean((a - b) ** 2)))


def raw_active(g: Gplvm) -> np.ndarray:
    return g.active * g.scale + g.mean


@pytest.fixture(scope="module")
def fitted() -> tuple[np.ndarray, dict[int, Gplvm]]:
    y = manifold()
    return y, {q: fit_gplvm(y, q, active=100, iterations=150) for q in (1, 2)}


def test_negative_log_likelihood_matches_numpy_and_scipy() -> None:
    rng = np.random.default_rng(3)
    n, d, q = 7, 3, 2
    x, y = rng.normal(size=(n, q)), rng.normal(size=(n, d))
    signal, gamma, noise = 1.7, 0.6, 0.05
    squared = ((x[:, None, :] - x[None, :, :]) ** 2).sum(-1)
    covariance = signal * np.exp(-0.5 * gamma * squared) + noise * np.eye(n)
    _, logdet = np.linalg.slogdet(covariance)
    direct = d / 2 * logdet + 0.5 * np.trace(np.linalg.inv(covariance) @ y @ y.T) + n * d / 2 * np.log(2 * np.pi)
    by_scipy = -sum(multivariate_normal(np.zeros(n), covariance).logpdf(y[:, i]) for i in range(d))
    value = negative_log_likelihood(torch.from_numpy(x), torch.from_numpy(y), torch.tensor(signal, dtype=torch.float64),
                                    torch.tensor(gamma, dtype=torch.float64), torch.tensor(noise, dtype=torch.float64))
    assert float(value) == pytest.approx(direct, abs=1e-9)
    assert float(value) == pytest.approx(by_scipy, abs=1e-9)


def test_negative_log_likelihood_gradients_are_those_of_the_formula() -> None:
    rng = np.random.default_rng(4)
    inputs = (torch.tensor(rng.normal(size=(6, 2)), requires_grad=True), torch.tensor(rng.normal(size=(6, 3)), requires_grad=True),
              *(torch.tensor(v, dtype=torch.float64, requires_grad=True) for v in (1.3, 0.8, 0.1)))
    assert torch.autograd.gradcheck(negative_log_likelihood, inputs)


def test_back_constraint_maps_the_active_rows_onto_the_latent_points_and_training_lowers_the_nll(fitted) -> None:
    _, models = fitted
    for g in models.values():
        np.testing.assert_allclose(g.encode(raw_active(g)), g.latent, rtol=0, atol=1e-10)
        assert g.info["nll"] < g.info["nll_initial"] - 1.0
        assert g.info["active"] == len(g.active) == 100 and g.info["iterations"] == 150 and g.info["seconds"] > 0


def test_gplvm_reconstructs_a_curved_manifold_better_than_pca(fitted) -> None:
    y, models = fitted
    # Measured: q = 1 gives 0.014 against PCA's 0.47; q = 2 gives 0.010 against 0.25 (the data noise is 0.01).
    for q, ratio in ((1, 0.3), (2, 0.2)):
        gplvm, pca = rms(models[q].reconstruct(y), y), rms(fit_pca(y, q).reconstruct(y), y)
        assert pca > 0.1
        assert gplvm < ratio * pca, (q, gplvm, pca)


def test_decode_interpolates_at_the_training_latent_points(fitted) -> None:
    _, models = fitted
    g = models[2]
    assert g.noise < 0.01  # the data's noise is small next to their unit variance, and training found that
    standardised_error = (g.decode(g.latent) - raw_active(g)) / g.scale
    # The posterior mean at a training point is off its observation by less than the noise's standard deviation.
    assert np.sqrt(np.mean(standardised_error**2)) < np.sqrt(g.noise)


def test_without_the_back_constraint_the_encoder_still_reaches_the_latent_points() -> None:
    y = manifold(seed=1)
    g = fit_gplvm(y, 2, active=80, iterations=100, back_constrained=False)
    np.testing.assert_allclose(g.encode(raw_active(g)), g.latent, rtol=0, atol=1e-10)
    assert g.info["back_constrained"] is False
    assert rms(g.reconstruct(y), y) < 0.5 * rms(fit_pca(y, 2).reconstruct(y), y)


def test_both_codecs_survive_a_file_round_trip(fitted) -> None:
    y, models = fitted
    g, p = models[2], fit_pca(y, 2)
    buffer = io.BytesIO()
    np.savez(buffer, **g.to_arrays("gplvm"), **p.to_arrays("pca"))
    buffer.seek(0)
    with np.load(buffer, allow_pickle=False) as arrays:
        g2, p2 = Gplvm.from_arrays(arrays, "gplvm"), PcaSynergy.from_arrays(arrays, "pca")
    x = g.encode(y[:50])
    np.testing.assert_array_equal(g2.decode(x), g.decode(x))
    np.testing.assert_array_equal(g2.encode(y[:50]), x)
    np.testing.assert_array_equal(p2.decode(p.encode(y[:50])), p.decode(p.encode(y[:50])))
    assert g2.info == g.info and g2.latent_dim == 2 and p2.latent_dim == 2


def test_farthest_points_reach_the_sparse_outliers_and_never_repeat() -> None:
    rng = np.random.default_rng(0)
    outliers = 10.0 * np.eye(5)
    z = np.concatenate([0.1 * rng.normal(size=(500, 5)), outliers])
    chosen = farthest_points(z, 6, seed=0)
    assert set(range(500, 505)) <= set(chosen.tolist())
    assert sorted(farthest_points(np.zeros((8, 2)), 8).tolist()) == list(range(8))


def test_pca_components_are_orthonormal_and_explain_decreasing_shares() -> None:
    y = manifold()
    p = fit_pca(y, 4)
    np.testing.assert_allclose(p.components @ p.components.T, np.eye(4), atol=1e-12)
    assert np.all(np.diff(p.explained) <= 0) and p.explained.sum() <= 1.0
    full = fit_pca(y, 6)
    np.testing.assert_allclose(full.reconstruct(y), y, atol=1e-12)
    assert full.explained.sum() == pytest.approx(1.0)


def test_bad_input_is_refused() -> None:
    y = manifold(n=20)
    for latent_dim in (0, 7):
        with pytest.raises(ValueError, match="latent_dim"):
            fit_pca(y, latent_dim)
        with pytest.raises(ValueError, match="latent_dim"):
            fit_gplvm(y, latent_dim)
    with pytest.raises(ValueError, match="samples"):
        fit_gplvm(y[:2], 2)
    with pytest.raises(ValueError, match="samples"):
        fit_pca(y[:1], 1)

"""The HMM + GMR of thesis §6.3.5: the regression step against a two-state case worked by hand, the phase-weighted
regression against plain GMR (the ``gmr`` package) when its weights are the GMM responsibilities, the phase's
progression, training on a chain of known segments, and the time alignment of demonstrations."""

from __future__ import annotations

import math

import numpy as np
import pytest
from gmr import GMM

from tactree.hmm_file import HmmFile
from tactree.planners.hmm_gmr import SAMPLE_FIELDS, HmmGmr, align_demonstrations, left_to_right, train_hmm_gmr


def two_state_model() -> HmmFile:
    means = np.array([[0.0, 1.0], [2.0, 3.0]])
    covars = np.array([[[1.0, 0.5], [0.5, 2.0]], [[0.5, -0.2], [-0.2, 1.0]]])
    return HmmFile(np.array([1.0, 0.0]), np.array([[0.9, 0.1], [0.0, 1.0]]), means, covars, observation=["x", "grip"],
                   notes={"state_ends": [[1.0, 0.1], [2.0, 0.1]]})


def test_gmr_step_matches_the_two_state_case_by_hand() -> None:
    model = HmmGmr(two_state_model(), inputs=["x"], outputs=["grip"])
    x = 0.8
    conditional = [1.0 + 0.5 / 1.0 * (x - 0.0), 3.0 + (-0.2 / 0.5) * (x - 2.0)]  # μ_b + Σ_ba Σ_aa⁻¹ (x − μ_a)
    density = [math.exp(-(x - 0.0) ** 2 / 2) / math.sqrt(2 * math.pi), math.exp(-(x - 2.0) ** 2 / (2 * 0.5)) / math.sqrt(2 * math.pi * 0.5)]
    weights = [d / sum(density) for d in density]
    np.testing.assert_allclose(model.conditional_means(np.array([x]))[:, 0], conditional)
    np.testing.assert_allclose(model.responsibilities(np.array([x])), weights)
    assert model.gmr(np.array([x]))[0] == pytest.approx(sum(w * c for w, c in zip(weights, conditional, strict=True)))


def random_model(rng: np.random.Generator, states: int = 4) -> HmmFile:
    d = len(SAMPLE_FIELDS)
    means = rng.normal(size=(states, d))
    factors = rng.normal(size=(states, d, d))
    covars = factors @ np.swapaxes(factors, 1, 2) + 0.5 * np.eye(d)
    ends = np.cumsum(rng.uniform(0.5, 1.5, states))
    transmat = np.eye(states)
    return HmmFile(np.eye(states)[0], transmat, means, covars, observation=list(SAMPLE_FIELDS),
                   notes={"state_ends": np.stack([ends, np.full(states, 0.2)], axis=1).tolist()})


def test_phase_weighted_regression_is_plain_gmr_with_the_responsibilities() -> None:
    rng = np.random.default_rng(3)
    file = random_model(rng)
    inputs, outputs = ["x", "y", "z", "grip"], ["vx", "vy", "vz", "gripper_velocity"]
    model = HmmGmr(file, inputs=inputs, outputs=outputs)
    gmm = GMM(4, priors=np.full(4, 0.25), means=file.means, covariances=file.covars)
    idx_in = [SAMPLE_FIELDS.index(n) for n in inputs]
    idx_out = [SAMPLE_FIELDS.index(n) for n in outputs]
    for _ in range(5):
        x = rng.normal(size=4)
        expected = gmm.predict(np.array(idx_in), x[None, :])[0]
        # the gmr package orders the outputs as in the joint space; ours as asked, which is that order here
        assert idx_out == sorted(idx_out)
        np.testing.assert_allclose(model.gmr(x), expected, rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(model.gmr(x, weights=model.responsibilities(x)), expected, rtol=1e-9, atol=1e-12)
        # and a phase-weighted step is the same conditional means under α instead
        step = model.step(0.7, x)
        np.testing.assert_allclose(step.outputs, step.alpha @ model.conditional_means(x))


def test_phase_starts_in_the_first_state_and_ends_in_the_last() -> None:
    model = HmmGmr(random_model(np.random.default_rng(0), states=5))
    times = np.linspace(0, model.duration + 1.0, 200)
    alphas = np.array([model.phase(t) for t in times])
    np.testing.assert_allclose(alphas.sum(axis=1), 1.0)
    assert np.argmax(alphas[0]) == 0 and np.argmax(alphas[-1]) == 4
    assert np.all(np.diff(np.argmax(alphas, axis=1)) >= 0), "the most likely state never goes back"


def test_a_model_without_state_ends_is_refused() -> None:
    file = two_state_model()
    bare = HmmFile(file.startprob, file.transmat, file.means, file.covars, observation=file.observation)
    with pytest.raises(ValueError, match="state ends"):
        HmmGmr(bare, inputs=["x"], outputs=["grip"])


def segmented_demo(rng: np.random.Generator, lengths: tuple[int, ...]) -> np.ndarray:
    """Samples that sit at three distinct levels, one after the other, for the given numbers of samples."""
    levels = np.array([[0.0] * 8, [1.0] * 8, [2.0] * 8])
    return np.concatenate([levels[i] + 0.05 * rng.normal(size=(n, 8)) for i, n in enumerate(lengths)])


def test_training_recovers_a_chain_of_segments() -> None:
    rng = np.random.default_rng(1)
    demos = [segmented_demo(rng, (100, 150, 100)), segmented_demo(rng, (100, 150, 100))]
    model = train_hmm_gmr(demos, 3, rate=100.0)
    np.testing.assert_allclose(model.means[:, 0], [0.0, 1.0, 2.0], atol=0.05)
    assert model.transmat[1, 0] == 0 and model.transmat[2, 0] == 0 and model.transmat[0, 2] == 0, "left to right only"
    np.testing.assert_allclose(np.array(model.notes["state_ends"])[:, 0], [1.0, 2.5, 3.5], atol=0.03)
    assert model.observation == list(SAMPLE_FIELDS)


def test_left_to_right_cuts_each_demonstration_in_equal_spans() -> None:
    demo = np.repeat(np.arange(4.0), 25)[:, None] * np.ones(8)
    start, transmat, means, _ = left_to_right([demo], 4)
    np.testing.assert_allclose(means[:, 0], [0, 1, 2, 3])
    assert start[0] == 1 and transmat[-1, -1] == 1 and np.allclose(transmat.sum(axis=1), 1)


def test_alignment_puts_the_same_phase_at_the_same_time() -> None:
    rng = np.random.default_rng(2)
    short, long = segmented_demo(rng, (100, 100, 100)), segmented_demo(rng, (100, 220, 100))
    middle = segmented_demo(rng, (100, 160, 100))
    aligned = align_demonstrations([short, long, middle])
    assert {len(a) for a in aligned} == {len(middle)}
    # after alignment every demonstration changes level where the reference does
    levels = np.array([np.round(a[:, 7]) for a in aligned])
    assert np.mean(levels == levels[2]) > 0.97

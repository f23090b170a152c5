"""Grasp-phase HMMs (§5.3.1, Eq. 5.1–5.2): EM within a topology keeps it, the forward filter equals hmmlearn's
posterior decoding at a window's end, and malformed models are refused.

The sequences here are a spring contact seen by a 3-axis fingertip sensor: the finger closes at a constant speed,
touches at 40 % of its travel and presses with a force that grows with closure, then holds; one sequence per
closure level and speed, as the §5.4.2 data set is built (there from the simulated hands).
"""

from __future__ import annotations

import numpy as np
import pytest

from tactree.perception.phase_hmm import ForwardFilter, PhaseModel, sequential_topology, train_phase_model

RATE = 50.0


def grasp(closure: float, speed: float, rng: np.random.Generator) -> np.ndarray:
    """A (T, 3) force sequence [N]: rest, approach, press to ``closure`` of the travel at ``speed`` (travel/s), hold."""
    t_close = closure / speed
    t = np.arange(0, t_close + 1.5, 1 / RATE)
    q = np.minimum(t * speed, closure)
    normal = 8.0 * np.maximum(q - 0.4, 0.0)
    force = np.stack([0.1 * normal, 0.2 * normal, normal], axis=1)
    return force + rng.normal(0, 0.03, size=force.shape)


def dataset(seed: int = 0) -> list[np.ndarray]:
    rng = np.random.default_rng(seed)
    return [grasp(c, v, rng) for c in (0.5, 0.6, 0.7, 0.8, 0.9, 1.0) for v in (0.4, 0.8)]


@pytest.fixture(scope="module")
def model3() -> PhaseModel:
    return train_phase_model(dataset(), 3, seed=0)


def test_sequential_topology_allows_staying_and_adjacent_moves_only() -> None:
    np.testing.assert_array_equal(sequential_topology(4), [[1, 1, 0, 0], [1, 1, 1, 0], [0, 1, 1, 1], [0, 0, 1, 1]])


@pytest.mark.parametrize("n_states", [2, 3, 4])
def test_em_keeps_the_sequential_topology_and_the_start_state(n_states: int) -> None:
    model = train_phase_model(dataset(), n_states, seed=1)
    assert np.all(model.transmat[~sequential_topology(n_states)] == 0)
    np.testing.assert_array_equal(model.startprob, np.eye(n_states)[0])
    np.testing.assert_allclose(model.transmat.sum(axis=1), 1.0)


def test_em_keeps_a_sparse_user_topology() -> None:
    cycle = np.eye(4, dtype=bool) | np.roll(np.eye(4, dtype=bool), 1, axis=1)  # 0→1→2→3→0 only
    model = train_phase_model(dataset(), 4, topology=cycle, seed=2)
    assert np.all(model.transmat[~cycle] == 0)


def test_phases_follow_the_grasp(model3: PhaseModel) -> None:
    """Free motion decodes to the first state and a held press to the last, in order."""
    seq = grasp(0.9, 0.4, np.random.default_rng(5))
    states = model3.map_states(seq)
    assert states[0] == 0 and states[-1] == 2
    assert np.all(np.diff(states) >= 0)  # a closing grasp never goes back a phase


def test_the_forward_filter_equals_posterior_decoding_at_the_windows_end(model3: PhaseModel) -> None:
    seq = grasp(0.8, 0.8, np.random.default_rng(6))
    forward = ForwardFilter(model3)
    for t, obs in enumerate(seq):
        p = forward.update(obs)
        if t % 7 == 0 or t == len(seq) - 1:
            np.testing.assert_allclose(p, model3.window_posteriors(seq[: t + 1])[-1], atol=1e-8)


def test_a_running_window_agrees_with_the_forward_filter_on_the_map_state(model3: PhaseModel) -> None:
    seq = np.concatenate([grasp(0.9, 0.4, np.random.default_rng(7)), grasp(0.6, 0.8, np.random.default_rng(8))[::-1]])
    forward = ForwardFilter(model3)
    running = np.array([forward.update(o).argmax() for o in seq])
    window = np.array([model3.window_posteriors(seq[max(0, t - 99): t + 1])[-1].argmax() for t in range(len(seq))])
    assert np.mean(running == window) > 0.95


def test_an_impossible_observation_does_not_break_the_filter(model3: PhaseModel) -> None:
    forward = ForwardFilter(model3)
    forward.update(np.zeros(3))
    p = forward.update(np.array([1e4, -1e4, 1e4]))  # far from every state's emission
    assert np.all(np.isfinite(p)) and p.sum() == pytest.approx(1.0)


def test_malformed_models_are_refused(model3: PhaseModel) -> None:
    good = model3.to_dict()
    with pytest.raises(ValueError, match=r"transmat rows \[1\] are not probability vectors"):
        PhaseModel(good["startprob"], np.array(good["transmat"]) * [[1], [2], [1]], good["means"], good["covars"])
    with pytest.raises(ValueError, match="transmat must be 3×3"):
        PhaseModel(good["startprob"], np.eye(2), good["means"], good["covars"])
    with pytest.raises(ValueError, match="covars must be 3×3×3"):
        PhaseModel(good["startprob"], good["transmat"], good["means"], np.ones((3, 2, 2)))
    with pytest.raises(ValueError, match="positive definite"):
        PhaseModel(good["startprob"], good["transmat"], good["means"], -np.array(good["covars"]))


def test_training_input_is_checked() -> None:
    with pytest.raises(ValueError, match="same observation dimension"):
        train_phase_model([np.zeros((10, 3)), np.zeros((10, 2))], 2)
    with pytest.raises(ValueError, match="allowed move in every row"):
        train_phase_model(dataset(), 3, topology=np.zeros((3, 3), dtype=bool))


def test_fingers_stepped_together_equal_each_stepped_alone(model3: PhaseModel) -> None:
    other = train_phase_model(dataset(seed=1), 3, seed=3)
    seqs = [grasp(0.8, 0.8, np.random.default_rng(9)), grasp(0.6, 0.4, np.random.default_rng(10))]
    n = min(len(s) for s in seqs)
    together, alone = ForwardFilter([model3, other]), [ForwardFilter(model3), ForwardFilter(other)]
    for t in range(n):
        both = together.update(np.stack([seqs[0][t], seqs[1][t]]))
        np.testing.assert_allclose(both, [alone[0].update(seqs[0][t]), alone[1].update(seqs[1][t])], atol=1e-12)
    with pytest.raises(ValueError, match="same numbers of states and features"):
        ForwardFilter([model3, train_phase_model(dataset(), 2, seed=0)])

"""The local synergy models of thesis ch. 7: the left-right HMM that segments the demonstrations never moves
backwards, the segmented GP-LVM rebuilds a curved motion better than global PCA, and a library's plans survive its
file."""

from __future__ import annotations

import numpy as np
import pytest

from tactree.planners.local_synergy import fit_library, load_library, segment, train_segmentation


def curved_set(types: int = 3, trials: int = 3, samples: int = 120, seed: int = 0) -> np.ndarray:
    """Trajectories (types, trials, samples, 5) of a curved three-phase motion: a bend out, a wait and a wrap in,
    each type to its own end, each trial with its own timing."""
    rng = np.random.default_rng(seed)
    out = np.zeros((types, trials, samples, 5))
    for g in range(types):
        end = rng.uniform(0.5, 1.5, 5)
        for k in range(trials):
            s = np.clip(np.linspace(0, 1, samples) + rng.normal(0, 0.01), 0, 1)
            bend = np.sin(np.pi * np.clip(s / 0.4, 0, 1)) * 0.4
            wrap = np.clip((s - 0.6) / 0.4, 0, 1) ** 2
            out[g, k] = np.stack([bend, bend ** 2, wrap * end[2], np.sin(2 * wrap) * end[3], wrap * end[4] + bend], axis=1)
            out[g, k] += rng.normal(0, 0.003, (samples, 5))
    return out


def test_the_left_right_hmm_stays_or_advances_by_one() -> None:
    data = curved_set()
    demos = [t for g in data for t in g]
    hmm = train_segmentation(demos, states=3)
    backwards_or_skips = np.triu(np.ones((3, 3)), 2) + np.tril(np.ones((3, 3)), -1)
    assert np.all(hmm.transmat_[backwards_or_skips > 0] == 0.0)
    assert hmm.startprob_[0] == pytest.approx(1.0)
    for demo in demos:
        steps = np.diff(segment(hmm, demo))
        assert set(np.unique(steps)) <= {0, 1}
        assert np.all(hmm.predict_proba(demo)[-1].argmax() == 2)


@pytest.fixture(scope="module")
def library():
    data = curved_set()
    ranges = np.array([[-1.0, 2.0]] * 5)
    return fit_library("test", [f"j{i}" for i in range(5)], ranges, data, ["a", "b", "c"], 100.0, latent_dims=(2,),
                       gplvm={"active": 120, "iterations": 150}), data


def test_the_segmented_gplvm_rebuilds_the_curved_motion_better_than_global_pca(library) -> None:
    lib, data = library
    errors = {}
    for method in ("pca", "pca_seg", "gplvm_seg"):
        model = lib.model(method, 2)
        errors[method] = np.mean([np.sqrt(np.mean((model.reconstruct(t) - t) ** 2)) for g in data for t in g])
    assert errors["gplvm_seg"] < 0.5 * errors["pca"], errors
    assert errors["pca_seg"] < errors["pca"], errors
    assert len(lib.model("gplvm_seg", 2).codecs) == 3 and len(lib.model("gplvm", 2).codecs) == 1


def test_a_plan_decodes_to_its_type_and_survives_the_file(library, tmp_path) -> None:
    lib, data = library
    model = lib.model("gplvm_seg", 2)
    plan = model.plan("b")
    assert plan.shape == (120, 5)
    assert np.sqrt(np.mean((plan - data[1].mean(axis=0)) ** 2)) < 0.05
    latents, weights = model.plans["b"]
    assert latents.shape == (3, 120, 2) and weights.shape == (120, 3)
    lib.save(tmp_path / "lib.npz")
    again = load_library(tmp_path / "lib.npz")
    assert again.grasps == ("a", "b", "c") and set(again.models) == set(lib.models)
    np.testing.assert_allclose(again.model("gplvm_seg", 2).plan("b"), plan, atol=1e-5)  # plans are stored as float32
    np.testing.assert_allclose(again.model("pca_seg", 2).reconstruct(data[0, 0]), lib.model("pca_seg", 2).reconstruct(data[0, 0]))
    with pytest.raises(KeyError, match="no plan for grasp type `z`"):
        model.plan("z")
    with pytest.raises(KeyError, match="no gplvm model at q = 3"):
        lib.model("gplvm", 3)

"""The synthetic armband: after the processing chain of §5.4.1 its envelope is the mixing matrix times the drives
(the generative side of Eq. 5.10), and the hum and drift it adds are what that chain removes."""

from __future__ import annotations

import numpy as np

from tactree.perception.semg import EmgProcessor
from tactree.sim.semg_synth import Armband, EmgSynthesizer, draw_armband


def test_the_envelope_of_the_synthetic_signal_is_the_mixed_drive() -> None:
    armband = draw_armband(np.random.default_rng(0))
    synth = EmgSynthesizer(armband, np.random.default_rng(1))
    drives = np.tile([0.2, 0.7], (4000, 1))
    envelope = EmgProcessor().process(synth.samples(drives))[2000:].mean(axis=0)
    # the chain's 20 Hz high-pass takes a little of the 20–450 Hz carrier
    np.testing.assert_allclose(envelope, armband.mixing @ [0.2, 0.7], rtol=0.08, atol=0.01)


def test_a_resting_arm_reads_only_the_noise_floor_once_the_chain_has_filtered_it() -> None:
    armband = Armband(np.full((8, 2), 0.5), noise=0.005, powerline=0.2, drift=0.2)
    raw = EmgSynthesizer(armband, np.random.default_rng(2)).samples(np.zeros((4000, 2)))
    assert np.sqrt(np.mean(raw[2000:] ** 2)) > 0.1  # hum and wander dominate the raw signal
    assert EmgProcessor().process(raw)[2000:].mean() < 0.02


def test_armbands_are_non_negative_and_differ_between_subjects() -> None:
    rng = np.random.default_rng(3)
    a, b = draw_armband(rng), draw_armband(rng)
    assert a.mixing.shape == (8, 2) and np.all(a.mixing >= 0) and np.all(b.mixing >= 0)
    assert not np.allclose(a.mixing, b.mixing)


def test_an_empty_block_gives_no_samples_and_leaves_the_stream_where_it_was() -> None:
    armband = Armband(np.zeros((8, 2)), noise=0.0, powerline=0.1, drift=0.0)
    a, b = EmgSynthesizer(armband, np.random.default_rng(5)), EmgSynthesizer(armband, np.random.default_rng(5))
    assert a.samples(np.zeros((0, 2))).shape == (0, 8)
    np.testing.assert_allclose(a.samples(np.zeros((30, 2))), b.samples(np.zeros((30, 2))))  # the hum's phase did not move

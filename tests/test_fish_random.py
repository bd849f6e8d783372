"""Per-fish random streams: SplitMix64's published outputs, and the compiled draws."""

from __future__ import annotations

import numpy as np

from aquarium.motion.fish_random import GOLDEN, mix64, stream_keys, uniform


def test_mix64_gives_splitmix64s_reference_outputs():
    # SplitMix64 seeded with 0 returns mix(GOLDEN), mix(2 GOLDEN), ... (Vigna's splitmix64.c).
    state = GOLDEN * np.arange(1, 3, dtype=np.uint64)
    np.testing.assert_array_equal(
        mix64(state), np.array([0xE220A8397B1DCDAF, 0x6E789E6AA1B965F4], dtype=np.uint64))


def test_uniform_draws_are_each_streams_words_as_53_bit_fractions():
    keys = stream_keys(11, np.arange(300))
    counter = np.random.default_rng(3).integers(0, 2**63, 300, dtype=np.uint64)
    u = uniform(keys, counter, 7)
    c = counter[:, None] + np.arange(7, dtype=np.uint64)
    words = mix64(keys[:, None] + c * GOLDEN)
    np.testing.assert_array_equal(u, (words >> np.uint64(11)).astype(np.float64) * 2.0**-53)
    assert np.all((u >= 0) & (u < 1))
    # A fish's draws do not depend on which other fish draw with it.
    np.testing.assert_array_equal(uniform(keys[5:6], counter[5:6], 7), u[5:6])
    np.testing.assert_array_equal(uniform(keys[::3], counter[::3], 7), u[::3])

"""Per-fish random streams: each fish draws from its own seeded stream, whatever the others do.

A single generator shared by all fish hands out numbers in the order fish ask for them, so adding
or removing one fish would change what every other fish draws next. Here fish ``uid`` (a number
given once, when the fish is created) owns the stream ``u_c = mix(key_uid + c * GOLDEN)``,
c = 0, 1, 2, ..., where ``mix`` is the SplitMix64 finaliser (a bijection on 64-bit words with
full avalanche) and ``key_uid = mix(mix(seed) + uid * GOLDEN)``. A fish's draws depend only on
the seed, its uid and how many numbers it has drawn: counter-based, vectorised over fish.
"""

from __future__ import annotations

import numpy as np
from numba import int64, njit, uint64

GOLDEN = np.uint64(0x9E3779B97F4A7C15)
_M1 = np.uint64(0xBF58476D1CE4E5B9)
_M2 = np.uint64(0x94D049BB133111EB)
_TO_UNIT = 2.0**-53


def mix64(x: np.ndarray) -> np.ndarray:
    """SplitMix64 finaliser of uint64 words (...,); arrays wrap modulo 2**64 as intended."""
    x = np.atleast_1d(np.asarray(x, dtype=np.uint64))
    x = (x ^ (x >> np.uint64(30))) * _M1
    x = (x ^ (x >> np.uint64(27))) * _M2
    return x ^ (x >> np.uint64(31))


def stream_keys(seed: int, uid: np.ndarray) -> np.ndarray:
    """(n,) uint64 stream keys of fish ``uid`` (n,) under ``seed``."""
    base = mix64(np.uint64(seed % 2**64))
    return mix64(base + np.atleast_1d(np.asarray(uid, dtype=np.uint64)) * GOLDEN)


@njit((uint64[:], uint64[:], int64), cache=True)
def uniform(keys, counter, n):
    """(len(keys), n) float64 in [0, 1): draws ``counter .. counter + n - 1`` (counter (len(keys),)
    uint64) of each stream; the caller advances its counters by ``n``. Compiled (numba): the
    scheduler draws for hundreds of fish a frame, and :func:`mix64` over their (n,) words
    was a dozen numpy passes; the words are the same."""
    out = np.empty((len(keys), n))
    for f in range(len(keys)):
        for c in range(n):
            x = keys[f] + (counter[f] + np.uint64(c)) * GOLDEN
            x = (x ^ (x >> np.uint64(30))) * _M1
            x = (x ^ (x >> np.uint64(27))) * _M2
            x = x ^ (x >> np.uint64(31))
            out[f, c] = float(x >> np.uint64(11)) * _TO_UNIT
    return out

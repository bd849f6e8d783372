"""Avoidance's compiled candidate gaps against every capsule pair measured by numpy."""

from __future__ import annotations

import numpy as np

from aquarium.motion.body_clearance import segment_distance
from aquarium.motion.candidate_gaps import candidate_gaps


def test_candidate_gaps_are_exact_within_the_margin_and_bounds_beyond(rng):
    n, w, m, h, span = 3, 5, 4, 20, 24
    def capsules(rows):
        start = rng.uniform(0, 0.3, (*rows, h, 1, 3))
        return start + np.cumsum(rng.uniform(-0.04, 0.04, (*rows, h, 3, 3)), axis=-2)
    c, o = capsules((n, w)), capsules((n, m))
    cpad, opad = rng.uniform(0.005, 0.02, (n, w, h, 2)), rng.uniform(0.005, 0.02, (n, m, h, 2))
    cvalid = rng.uniform(size=(n, w, h)) < 0.9
    ovalid = rng.uniform(size=(n, m, h)) < 0.9
    margin = np.array([0.0, 0.03, 0.1])
    a, wc, b = np.nonzero(rng.uniform(size=(n, w, m)) < 0.7)
    per_frame = np.full((n, w, span), np.inf)
    candidate_gaps(a, wc, b, c, cpad, o, opad, cvalid, ovalid, margin, per_frame, h)
    # Every capsule pair exactly, by numpy: (P, H) least gap of each (candidate, plan) pair.
    exact = np.full((len(a), h), np.inf)
    for p in range(2):
        for q in range(2):
            d = segment_distance(c[a, wc, :, p], c[a, wc, :, p + 1], o[a, b, :, q],
                                 o[a, b, :, q + 1])
            exact = np.minimum(exact, d - cpad[a, wc, :, p] - opad[a, b, :, q])
    exact = np.where(cvalid[a, wc] & ovalid[a, b], exact, np.inf)
    truth = np.full((n, w, h), np.inf)
    np.minimum.at(truth, (a, wc), exact)
    assert np.all(np.isinf(per_frame[..., h:]))
    got = per_frame[..., :h]
    # Exact where the true least gap is within the chooser's margin (its bounding spheres then
    # are too), a lower bound elsewhere; untouched (+inf) where nothing is valid.
    inside = truth < margin[:, None, None]
    assert inside.sum() > 50 and (np.isfinite(truth) & ~inside).sum() > 50
    np.testing.assert_allclose(got[inside], truth[inside], rtol=0, atol=1e-12)
    assert np.all(got[~inside] <= truth[~inside] + 1e-12)
    np.testing.assert_array_equal(np.isinf(got), np.isinf(truth))

"""The midline residuals: the model's centre line against the blob's skeleton, both ways, so a
body folded back along itself (which the one-sided outline residuals cannot see) is caught."""

from __future__ import annotations

import numpy as np

from aquarium.extract.evaluation import MIDLINE_POINTS, midline_gaps, polyline_distance


def test_polyline_distance_is_the_distance_to_the_nearest_segment():
    polyline = np.array([[[0.0, 0.0], [10.0, 0.0], [10.0, 10.0]]])
    points = np.array([[[5.0, 3.0], [13.0, 5.0], [-4.0, -3.0], [12.0, 14.0]]])
    # Perpendicular to the first segment; to the second; beyond the first end (3-4-5); beyond
    # the last end.
    expected = [3.0, 3.0, 5.0, np.hypot(2.0, 4.0)]
    np.testing.assert_allclose(polyline_distance(points, polyline)[0], expected)


def test_a_centre_line_on_the_skeleton_has_no_gap_and_a_parallel_one_its_offset():
    skeleton = np.stack([np.linspace(0.0, 100.0, 21), np.zeros(21)], axis=1)
    on = np.stack([np.linspace(0.0, 100.0, 28), np.zeros(28)], axis=1)
    beside = on + (0.0, 4.0)
    gaps = midline_gaps(np.stack([on, beside]), skeleton)
    assert gaps.shape == (2, 2 * MIDLINE_POINTS)
    np.testing.assert_allclose(gaps[0], 0.0, atol=1e-9)
    np.testing.assert_allclose(gaps[1], 4.0)


def test_a_tail_folded_back_along_the_body_leaves_the_skeleton_tail_uncovered():
    skeleton = np.stack([np.linspace(0.0, 100.0, 21), np.zeros(21)], axis=1)
    # The model runs out to x = 60 and folds back to x = 20: every one of its points lies on
    # the skeleton, but the skeleton beyond x = 60 is 40 px from the model at its tip.
    out = np.linspace(0.0, 60.0, 16)
    back = np.linspace(60.0, 20.0, 13)[1:]
    folded = np.stack([np.concatenate([out, back]), np.zeros(28)], axis=1)
    gaps = midline_gaps(folded[None], skeleton)[0]
    np.testing.assert_allclose(gaps[:MIDLINE_POINTS], 0.0, atol=1e-9)
    assert np.isclose(gaps[MIDLINE_POINTS:].max(), 40.0)

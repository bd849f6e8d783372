"""The evaluation of extracted poses against the truth, on cases computed by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest

from aquarium.groundtruth.evaluate import evaluate, frame_errors

L = 0.2


def _truth(count: int) -> np.ndarray:
    poses = np.zeros((count, 9))
    poses[:, 0] = np.linspace(-0.2, 0.2, count)
    poses[:, 1] = 0.2
    poses[:, 3] = np.radians(170.0)  # near the wrap, where a naive difference goes wrong
    poses[:, 5:] = np.radians([5.0, -3.0, 2.0, 8.0])
    return poses


def test_a_perfect_extraction_has_no_error():
    truth = _truth(6)
    result = evaluate(np.arange(6), truth, np.arange(6), truth, L)
    assert result["frames"] == result["matched"] == 6
    assert result["lost"] == 0 and result["flips"] == 0
    for name in ("g_pct_L", "heading_deg", "pitch_deg", "bends_deg"):
        assert result[f"{name}.rmse"] == 0.0 and result[f"{name}.max"] == 0.0


def test_errors_lost_frames_and_flips_as_computed_by_hand():
    truth = _truth(5)
    found = truth.copy()
    found[0, 0] += 0.01 * L  # G off by 1 % of L
    found[0, 5:] += np.radians([1.0, 2.0, 3.0, 4.0])
    found[1, 3] += np.radians(3.0)  # heading 173 deg
    found[1, 4] -= np.radians(2.0)
    found[2, 3] = np.radians(-15.0)  # 175 deg off across the wrap: head and tail swapped
    found[4] = np.nan  # marked lost
    # Frame 3 is missing; frame 9 is not in the truth and is ignored.
    frames = np.array([0, 1, 2, 4, 9])
    found = np.vstack([found[[0, 1, 2, 4]], truth[:1]])
    result = evaluate(np.arange(5), truth, frames, found, L)

    assert result["frames"] == 5 and result["matched"] == 3
    assert result["lost"] == 2 and result["lost.frame_idxs"] == [3, 4]
    assert result["flips"] == 1 and result["flips.frame_idxs"] == [2]
    assert result["g_pct_L.rmse"] == pytest.approx(math.sqrt(1.0 / 3.0))
    assert result["g_pct_L.p50"] == pytest.approx(0.0, abs=1e-9)
    assert result["g_pct_L.max"] == pytest.approx(1.0)
    assert result["heading_deg.rmse"] == pytest.approx(math.sqrt((3.0**2 + 175.0**2) / 3.0))
    assert result["heading_deg.max"] == pytest.approx(175.0)
    assert result["pitch_deg.rmse"] == pytest.approx(math.sqrt(4.0 / 3.0))
    # Bends: RMSE over all 4 x 3 bend differences; per frame the RMS over four.
    assert result["bends_deg.rmse"] == pytest.approx(math.sqrt(30.0 / 12.0))
    assert result["bends_deg.max"] == pytest.approx(math.sqrt(30.0 / 4.0))
    # Worst relative to the targets (1 % L, 2 deg, 3 deg, 3 deg): the flip (87.5 x), the
    # 3 deg heading (1.5 x), then the 1 % G (1.0 x).
    assert result["worst.frame_idxs"] == [2, 1, 0]
    np.testing.assert_allclose(result["worst.target_ratio"], [87.5, 1.5, 1.0])


def test_signed_errors_per_frame():
    truth = _truth(2)
    found = truth.copy()
    found[:, 5] -= np.radians(4.0)
    found[1, 3] = np.radians(-178.0)  # +12 deg across the wrap
    errors = frame_errors(np.arange(2), truth, np.arange(2), found, L)
    np.testing.assert_allclose(errors.bends_deg[:, 0], [-4.0, -4.0])
    np.testing.assert_allclose(errors.heading_deg, [0.0, 12.0], atol=1e-9)


def test_nothing_matched_gives_nan_figures_and_every_frame_lost():
    truth = _truth(3)
    result = evaluate(np.arange(3), truth, np.arange(3), np.full((3, 9), np.nan), L)
    assert result["lost"] == 3 and result["matched"] == 0
    assert math.isnan(result["g_pct_L.rmse"]) and result["worst.frame_idxs"] == []


def test_a_frame_listed_twice_is_refused():
    truth = _truth(3)
    with pytest.raises(ValueError, match="twice"):
        evaluate(np.arange(3), truth, np.array([0, 0, 1]), truth, L)

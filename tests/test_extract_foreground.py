"""The fish's silhouette and distance images: exact and reproducible distances, and a
silhouette at the edges' half-contrast level rather than the threshold's blur skirt."""

from __future__ import annotations

import cv2
import numpy as np
import scipy.ndimage

from aquarium.extract.foreground import Lost, exact_distance, find_fish, half_contrast


def test_distances_are_the_exact_transform_on_every_call():
    rng = np.random.default_rng(3)
    for _ in range(5):
        image = (rng.random((70, 150)) > 0.02).astype(np.uint8)
        first = exact_distance(image)
        # scipy's exact Euclidean transform, float64: the squares of distances between pixel
        # centres are integers, so float32 rounding of their roots is all that may differ.
        exact = scipy.ndimage.distance_transform_edt(image)
        np.testing.assert_allclose(first, exact, rtol=1e-6, atol=0)
        for _ in range(10):
            np.testing.assert_array_equal(exact_distance(image), first)


def _blurred_disc(radius: float, contrast: float, sigma: float):
    """A dark disc of ``radius`` px (centre (60.5, 50.5) in OrthoView pixels) on a background
    of 200, drawn at 8x and averaged down, then blurred by ``sigma`` px: (frame, background)."""
    fine = np.zeros((100 * 8, 120 * 8), np.float32)
    cv2.circle(fine, (60 * 8 + 4, 50 * 8 + 4), int(radius * 8), 1.0, -1)
    cover = cv2.resize(fine, (120, 100), interpolation=cv2.INTER_AREA)
    frame = cv2.GaussianBlur(200.0 - contrast * cover, (0, 0), sigma)
    return np.round(frame).astype(np.uint8), np.full((100, 120), 200, np.uint8)


def test_the_silhouette_is_the_half_contrast_level_not_the_blur_skirt():
    radius = 12.0
    frame, background = _blurred_disc(radius, contrast=150.0, sigma=1.2)
    obs = find_fish(frame, background, threshold=10)
    # A disc of radius r covers about pi r^2 pixel centres; the area's radius is within a
    # pixel's rounding (0.5 px) of r, while the threshold's blob reaches ~2 sigma further.
    assert abs(np.sqrt(obs.mask.sum() / np.pi) - radius) < 0.5
    diff = cv2.subtract(background, frame)
    skirt = (diff > 5).astype(np.uint8)
    assert np.sqrt(skirt.sum() / np.pi) > radius + 1.5


def test_a_faint_part_keeps_its_own_half_level_and_holes_are_filled():
    diff = np.zeros((40, 80), np.uint8)
    diff[10:30, 10:40] = 120  # a dark head
    diff[16:24, 40:70] = 30  # a faint tail, more than the radius away from the head's peak
    diff[18:22, 20:24] = 20  # a pale spot inside the head
    blob = (diff > 5).astype(np.uint8)
    mask = half_contrast(diff, blob)
    assert mask[20, 60] == 1 and mask[20, 21] == 1  # the tail stays, the spot is no hole
    assert mask.sum() == 20 * 30 + 8 * 30


def test_nothing_outside_the_water_counts():
    # A dark fish inside the tank and its mirror image behind the wall at column 60, joined
    # to it: with the water's region the blob stops at the wall, and a mirror image alone
    # beyond it is no fish.
    background = np.full((80, 120), 200, np.uint8)
    frame = background.copy()
    frame[30:40, 30:70] = 60  # fish (columns 30..59) and mirror image (60..69)
    water = (0, 0, 60, 80)
    joined = find_fish(frame, background, threshold=10)
    clipped = find_fish(frame, background, threshold=10, water=water)
    assert joined.area == 10 * 40
    assert clipped.area == 10 * 30
    # The silhouette is the joined one's, cut at the wall.
    def columns(obs):
        return set((np.flatnonzero(obs.mask.any(axis=0)) + obs.box[0]).tolist())

    assert columns(clipped) == {c for c in columns(joined) if c < 60}
    assert max(columns(clipped)) == 59
    alone = background.copy()
    alone[30:40, 70:100] = 60
    assert isinstance(find_fish(alone, background, threshold=10, water=water), Lost)

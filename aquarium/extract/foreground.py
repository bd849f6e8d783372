"""The fish in one view of one frame (paper 3.3, step 1): background difference, threshold,
morphological clean-up, the blob nearest the prediction, and the two distance images the fit
samples along the model's outline.

Every image here is greyscale uint8 (h, w); pixel coordinates follow OrthoView (col, row),
a pixel's centre at +0.5, and boxes are ``(x0, y0, x1, y1)`` with x1, y1 exclusive.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

# A pixel is foreground when it differs from the background by this many noise deviations,
# and by at least MIN_CONTRAST grey levels (compression noise is not Gaussian).
NOISE_DEVIATIONS = 6.0
MIN_CONTRAST = 10
# A blob may grow from its sure pixels into those above LOW_SHARE of the threshold (at least
# MIN_LOW grey levels): a larva's tail is fainter than its head.
LOW_SHARE, MIN_LOW = 0.5, 5
MIN_STRONG = 3  # sure pixels a blob needs
# A second blob at least this fraction of the chosen one's area makes the frame ambiguous.
RIVAL_AREA = 0.5
RIVAL_REACH = 0.35  # while tracking, within this share of the search reach of the prediction
# Blobs smaller than this fraction of the expected fish area are noise.
MIN_AREA_FRACTION = 0.25
MIN_AREA = 12  # pixels, before the fish's area is known
EDGE_BAND = 5  # Canny edges count only within this many pixels of the blob (others are scenery)
FAR = 1e3  # distance (pixels) reported where an image has no edge at all
SMOOTHING_SIGMA = 1.0  # pixels, the blur of the distance images the fit samples
PEAK_RADIUS = 3  # pixels: an edge's full contrast is reached this far inside it (blur ~1 px)


def median_background(frames: np.ndarray) -> np.ndarray:
    """Per-pixel temporal median (h, w) uint8 of sampled frames (n, h, w) uint8: a fish that
    moves is absent from more than half of them."""
    return np.median(frames, axis=0).astype(np.uint8)


def contrast(frame: np.ndarray, background: np.ndarray, dark: bool) -> np.ndarray:
    """How much darker (``dark``) or lighter each pixel is than the background, (h, w) uint8
    (0 where it differs the other way)."""
    return cv2.subtract(background, frame) if dark else cv2.subtract(frame, background)


def fish_is_dark(frame: np.ndarray, background: np.ndarray, threshold: int) -> bool:
    """Whether the pixels that differ clearly from the background are mostly darker."""
    diff = frame.astype(np.int16) - background
    return int(np.count_nonzero(diff < -threshold)) >= int(np.count_nonzero(diff > threshold))


def noise_threshold(frame: np.ndarray, background: np.ndarray) -> int:
    """The grey-level difference (int) above which a pixel is surely foreground, from the
    median absolute difference of a whole frame (the fish is a small part of it)."""
    diff = cv2.absdiff(frame, background)
    sigma = 1.4826 * float(np.median(diff)) + 0.5  # +0.5: integer levels quantise the noise
    return int(max(MIN_CONTRAST, round(NOISE_DEVIATIONS * sigma)))


@dataclass(frozen=True)
class Observation:
    """The chosen blob of one view in a region of interest ``box`` of the frame.

    Attributes
    ----------
    box : (x0, y0, x1, y1) of the region in the frame's pixels.
    mask : (h, w) uint8 0/1, the blob.
    sdf : (h, w) float32, signed distance to the blob's boundary (pixels, positive outside).
    edges : (h, w) float32, distance to the nearest Canny edge near the blob (pixels).
    area : pixels in the blob.
    centroid : (2,) float64, the blob's centre in frame pixels (col, row).
    """

    box: tuple[int, int, int, int]
    mask: np.ndarray
    sdf: np.ndarray
    edges: np.ndarray
    area: int
    centroid: np.ndarray


@dataclass(frozen=True)
class Lost:
    """Why a view shows no usable fish in a frame: ``reason`` is a short phrase."""

    reason: str


def find_fish(
    frame: np.ndarray,
    background: np.ndarray,
    threshold: int,
    near: np.ndarray | None = None,
    reach: float | None = None,
    expected_area: float | None = None,
    pad: int = 12,
    prefer: np.ndarray | None = None,
    dark: bool = True,
    water: tuple[int, int, int, int] | None = None,
) -> Observation | Lost:
    """The fish's blob in ``frame``: the one nearest ``near`` (2,) pixels, searched within
    ``reach`` pixels of it (the whole frame when either is None; then the blob nearest
    ``prefer`` (2,), else the largest). ``dark``: the fish is darker than the background
    (else lighter); the other sign is a ghost of where the fish was, not the fish. ``water``
    (x0, y0, x1, y1): the pixels where the fish can be (the tank's inside); nothing outside
    counts (a wall mirrors a fish that swims along it, and the mirror image lies behind the
    wall's inner face).

    Returns :class:`Lost` when no blob is large enough, when two comparable blobs compete,
    or when the fish touches the frame's edge (part of it is out of view).
    """
    h, w = frame.shape
    if near is None or reach is None:
        prefer = near if prefer is None else prefer
        near, window = None, (0, 0, w, h)
    else:
        x0, y0 = np.floor(np.asarray(near) - reach).astype(int)
        x1, y1 = np.ceil(np.asarray(near) + reach).astype(int)
        window = (max(x0, 0), max(y0, 0), min(x1, w), min(y1, h))
        if window[2] - window[0] < 4 or window[3] - window[1] < 4:
            return Lost("out of view")
    wx0, wy0, wx1, wy1 = window
    diff = contrast(frame[wy0:wy1, wx0:wx1], background[wy0:wy1, wx0:wx1], dark)
    if water is not None:
        diff = outside_zeroed(diff, water, (wx0, wy0))
    # Hysteresis: blobs of the low threshold that hold pixels above the high one, so a faint
    # tail stays attached to its darker head.
    binary = (diff > max(MIN_LOW, round(LOW_SHARE * threshold))).astype(np.uint8)
    # Opening removes isolated noise pixels; closing bridges a faint stripe across the body.
    binary = cv2.morphologyEx(binary, cv2.MORPH_OPEN, np.ones((2, 2), np.uint8))
    binary = cv2.morphologyEx(binary, cv2.MORPH_CLOSE, np.ones((3, 3), np.uint8))
    count, labels, stats, centroids = cv2.connectedComponentsWithStats(binary, connectivity=8)
    strong = np.bincount(labels[diff > threshold], minlength=count)[1:]
    areas = stats[1:, cv2.CC_STAT_AREA]
    min_area = MIN_AREA if expected_area is None else MIN_AREA_FRACTION * expected_area
    candidates = np.flatnonzero((areas >= min_area) & (strong >= MIN_STRONG)) + 1
    if len(candidates) == 0:
        return Lost("no fish")
    centres = centroids[candidates] + (wx0, wy0) + 0.5
    near = near if near is not None else prefer
    if near is None:
        order = np.argsort(-stats[candidates, cv2.CC_STAT_AREA])
    else:
        # Nearest by centroid, less half the blob's size, so a big blob near the point wins.
        size = np.sqrt(stats[candidates, cv2.CC_STAT_AREA])
        order = np.argsort(np.linalg.norm(centres - near, axis=1) - 0.5 * size)
    if window != (0, 0, w, h):
        x, y, bw, bh = (stats[candidates, i] for i in range(4))
        cut = (x == 0) | (y == 0) | (x + bw == wx1 - wx0) | (y + bh == wy1 - wy0)
        if cut.any():
            # A blob runs out of the search window: look again in the whole frame.
            return find_fish(frame, background, threshold, None, None, expected_area, pad,
                             near, dark, water)
    chosen = candidates[order[0]]
    area = int(stats[chosen, cv2.CC_STAT_AREA])
    rivals = stats[candidates[order[1:]], cv2.CC_STAT_AREA] >= RIVAL_AREA * area
    if reach is not None and near is not None:
        # Tracking: only a comparable blob about as near as the fish confuses it (a
        # reflection in the surface or a wall lies further off).
        gaps = np.linalg.norm(centres[order[1:]] - near, axis=1)
        rivals &= gaps < RIVAL_REACH * reach
    if rivals.any():
        return Lost("two blobs")
    bx, by, bw, bh = stats[chosen, :4]
    bx, by = bx + wx0, by + wy0
    if bx == 0 or by == 0 or bx + bw == w or by + bh == h:
        return Lost("touches the edge")
    box = (max(bx - pad, 0), max(by - pad, 0), min(bx + bw + pad, w), min(by + bh + pad, h))
    x0, y0, x1, y1 = box
    # The padded box may reach past the search window; the blob itself lies inside it.
    mask = np.zeros((y1 - y0, x1 - x0), np.uint8)
    ix0, iy0, ix1, iy1 = max(x0, wx0), max(y0, wy0), min(x1, wx1), min(y1, wy1)
    mask[iy0 - y0 : iy1 - y0, ix0 - x0 : ix1 - x0] = (
        labels[iy0 - wy0 : iy1 - wy0, ix0 - wx0 : ix1 - wx0] == chosen
    )
    diff = contrast(frame[y0:y1, x0:x1], background[y0:y1, x0:x1], dark)
    mask = half_contrast(diff if water is None else outside_zeroed(diff, water, (x0, y0)), mask)
    return Observation(
        box=box,
        mask=mask,
        sdf=smoothed(signed_distance(mask)),
        edges=smoothed(edge_distance(frame[y0:y1, x0:x1], mask, threshold)),
        area=area,
        centroid=centres[order[0]],
    )


def outside_zeroed(
    image: np.ndarray, region: tuple[int, int, int, int], origin: tuple[int, int]
) -> np.ndarray:
    """A copy of ``image`` (h, w), whose pixel (0, 0) is the frame's ``origin`` (col, row),
    with 0 outside the frame's ``region`` (x0, y0, x1, y1)."""
    out = np.zeros_like(image)
    h, w = image.shape
    x0, y0 = max(region[0] - origin[0], 0), max(region[1] - origin[1], 0)
    x1, y1 = min(region[2] - origin[0], w), min(region[3] - origin[1], h)
    if x1 > x0 and y1 > y0:
        out[y0:y1, x0:x1] = image[y0:y1, x0:x1]
    return out


def half_contrast(diff: np.ndarray, blob: np.ndarray) -> np.ndarray:
    """The fish's silhouette (h, w) uint8 0/1 within its thresholded ``blob`` (h, w) 0/1: the
    pixels whose contrast ``diff`` (h, w) uint8 reaches half the strongest contrast near them
    (within :data:`PEAK_RADIUS` px), closed within the blob, the largest such region with its
    holes filled.

    The threshold that finds the blob sits far below a fish's contrast, so the blob also holds
    the skirt that optical blur spreads round the fish (on ground truth 1.1 to 1.7 px beyond
    the true outline, more on the darker side, less at the pointed snout). The half-level of
    an edge is where the edge itself is (where Canny finds it, too); taken against the local
    peak it also holds for a faint tail. Where a faint part meets a much darker one, its first
    pixels fall below the darker part's half-level: the closing bridges that gap (it adds no
    skirt along a straight or convex edge)."""
    size = 2 * PEAK_RADIUS + 1
    disc = cv2.getStructuringElement(cv2.MORPH_ELLIPSE, (size, size))
    peak = cv2.dilate(diff * blob, disc)
    strong = ((blob > 0) & (2 * diff.astype(np.int16) >= peak)).astype(np.uint8)
    strong = cv2.morphologyEx(strong, cv2.MORPH_CLOSE, disc) & blob
    contours, _ = cv2.findContours(strong, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
    out = np.zeros_like(blob)
    if contours:
        largest = max(contours, key=cv2.contourArea)
        cv2.drawContours(out, [largest], -1, 1, thickness=cv2.FILLED)
    return out


def smoothed(distance: np.ndarray) -> np.ndarray:
    """A distance image (h, w) float32 blurred by :data:`SMOOTHING_SIGMA` pixels. Bilinear
    samples of a raw distance transform have kinks at every pixel centre, so least-squares
    steps and their finite-difference Jacobian jump between cells (on ground truth: heading
    RMSE 2.0° raw, 1.4° smoothed, and fewer iterations)."""
    return cv2.GaussianBlur(distance, (5, 5), SMOOTHING_SIGMA)


def exact_distance(image: np.ndarray) -> np.ndarray:
    """(h, w) float32: the Euclidean distance (pixels) from each nonzero pixel of ``image``
    (h, w) uint8 to the nearest zero pixel's centre (0 on zero pixels), exact and the same on
    every call.

    OpenCV's DIST_MASK_PRECISE is the exact transform up to float rounding, but that rounding
    differs from call to call (by up to 4e-6 px on half of the calls), and the tracker carries
    such a difference into visibly different poses. Squared distances between pixel centres
    are integers, so rounding the square recovers the exact value whatever the rounding was.
    """
    distance = cv2.distanceTransform(image, cv2.DIST_L2, cv2.DIST_MASK_PRECISE)
    return np.sqrt(np.rint(distance * distance))


def signed_distance(mask: np.ndarray) -> np.ndarray:
    """(h, w) float32: distance (pixels) from each pixel centre to the mask's boundary,
    positive outside, negative inside, about zero on the boundary."""
    outside = exact_distance(1 - mask)
    inside = exact_distance(mask)
    return np.where(mask > 0, 0.5 - inside, outside - 0.5).astype(np.float32)


def edge_distance(image: np.ndarray, mask: np.ndarray, threshold: int) -> np.ndarray:
    """(h, w) float32: distance (pixels) to the nearest Canny edge of ``image`` within
    :data:`EDGE_BAND` pixels of ``mask`` (edges of the scenery further away are ignored)."""
    blurred = cv2.GaussianBlur(image, (3, 3), 0)
    # Sobel magnitudes run about 4x the grey-level step across an edge.
    edges = cv2.Canny(blurred, 2 * threshold, 4 * threshold)
    band = cv2.dilate(mask, np.ones((2 * EDGE_BAND + 1,) * 2, np.uint8))
    edges = edges * band
    if not edges.any():
        return np.full(mask.shape, FAR, np.float32)
    return exact_distance((edges == 0).astype(np.uint8))

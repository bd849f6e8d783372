"""Model calibration (paper 3.2.3, and beyond it the width profile): the filmed fish's
:class:`FishShape` from its top-view midline and widths and its side-view thickness.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import scipy.optimize

from aquarium.body.shape import SNOUT_POWERS, FishShape, profile
from aquarium.body.skeleton import JOINT_STATIONS, joint_positions
from aquarium.pose import RZ
from aquarium.views import OrthoView

FIN_WIDTH_PX, FIN_WIDTH_SHARE = 2.0, 0.15  # an edge-on caudal fin is no wider (body_length_px)
FIN_MIN_SHARE = 0.12  # a thin end shorter than this share of the midline is body (see below)
FIN_THIN_SHARE = 0.8  # of the points from the fin line's start to the end, this many are thin
HEIGHT_PERCENTILE = 90  # of the side blob's column thicknesses: robust to a fin's tip


def body_length_px(arc: np.ndarray, widths: np.ndarray) -> float:
    """Snout-to-joint-7 length (pixels) along a head-first midline with arc lengths (M,) and
    full widths (M,) pixels.

    Behind joint 7 a top view sees the caudal fin edge-on: a trailing line thinner than any
    body station (:data:`FIN_WIDTH_PX`, or :data:`FIN_WIDTH_SHARE` of the maximum width; a
    peduncle is about a fifth of it). When the blob ends in such a line over at least
    :data:`FIN_MIN_SHARE` of its length, the body ends where the line begins; otherwise the
    fin is not in the blob (too thin or too faint) and the body is the whole midline. An
    edge-on caudal fin reaches about a fifth of the midline beyond joint 7 (DESIGN.md: 0.25 L);
    a thin stretch shorter than :data:`FIN_MIN_SHARE` is the peduncle's own end, which the
    blob's silhouette shows 2 px wide where it is under 3 px (90 px fish of the test clips).
    """
    thin = widths <= max(FIN_WIDTH_PX, FIN_WIDTH_SHARE * widths.max())
    # Share of thin points from each point to the end: the fin line begins where the rest is
    # nearly all thin (a blurred line has wider specks).
    rest = np.cumsum(thin[::-1])[::-1] / np.arange(len(thin), 0, -1)
    long_enough = arc[-1] - arc >= FIN_MIN_SHARE * arc[-1]
    behind_widest = np.arange(len(arc)) > np.argmax(widths)
    start = np.flatnonzero((rest >= FIN_THIN_SHARE) & long_enough & behind_widest & thin)
    return float(arc[start[0]]) if len(start) else float(arc[-1])


def fit_width_profile(
    stations: np.ndarray, widths: np.ndarray
) -> tuple[float, float, float, float]:
    """``(maximum, peak, end, snout power)`` of :func:`aquarium.body.shape.profile` that best
    fit full widths (or heights) (M,) (any unit) at body stations (M,) in [0, 1] (robust loss:
    a pectoral fin, a dorsal fin or a shadow widens a few stations)."""

    def residual(x):
        return x[0] * profile(stations, x[1], x[2], x[3]) - widths

    start = [float(np.percentile(widths, 95)), 0.3, 0.3, 0.5]
    fit = scipy.optimize.least_squares(
        residual, start, bounds=([1e-9, 0.05, 0.05, SNOUT_POWERS[0]],
                                 [np.inf, 0.8, 1.0, SNOUT_POWERS[1]]),
        loss="soft_l1", f_scale=max(0.05 * start[0], 1e-9),
    )
    return tuple(float(v) for v in fit.x)


def calibrate_shape(
    arc_px: np.ndarray,
    widths_px: np.ndarray,
    top_ppm: float,
    side_thickness_px: np.ndarray | None = None,
    side_ppm: float | None = None,
) -> FishShape:
    """The fish's shape from a head-first midline's arc lengths (M,) and full widths (M,) in
    top-view pixels, and optionally the side blob's vertical thickness per column (C,) pixels.

    Without a side view the height keeps the default proportion of the fitted length.
    """
    length_px = body_length_px(arc_px, widths_px)
    on_body = arc_px <= length_px
    stations = arc_px[on_body] / length_px
    max_width, widest_at, peduncle, snout = fit_width_profile(stations, widths_px[on_body])
    length = length_px / top_ppm
    height = None
    if side_thickness_px is not None and len(side_thickness_px) and side_ppm:
        height = float(np.percentile(side_thickness_px, HEIGHT_PERCENTILE)) / side_ppm
    return FishShape(
        length=length,
        max_width=max_width / top_ppm,
        max_height=height,
        widest_at=widest_at,
        peduncle_width=peduncle,
        snout_width=snout,
    )


def column_thickness(mask: np.ndarray) -> np.ndarray:
    """Vertical thickness (C,) pixels of a blob (h, w) 0/1 in each column it occupies."""
    counts = mask.sum(axis=0)
    return counts[counts > 0].astype(np.float64)


SIZE_FACTORS = np.linspace(0.6, 1.5, 10)  # candidate scalings of a measured width or height


def refine_size(shape: FishShape, field: str, cost, factors=SIZE_FACTORS) -> FishShape:
    """``shape`` with ``field`` ("max_width", "max_height" or "length") rescaled by the one
    of ``factors`` whose shape has the lowest ``cost(shape)``.

    A blob's thickness measured directly counts the fins with the body (a dorsal and an anal
    fin make a side view look far taller); the model's outline, fitted with a robust loss,
    treats the fins as the outliers they are."""
    base = getattr(shape, field)
    candidates = [dataclasses.replace(shape, **{field: float(base * f)}) for f in SIZE_FACTORS]
    costs = [cost(candidate) for candidate in candidates]
    return candidates[int(np.argmin(costs))]


HEIGHT_STATIONS = np.linspace(0.02, 0.98, 49)  # where the side view's thickness is read
# A station counts when the body there runs at least this much across the side view (cos of
# the angle to the image plane): a fish facing the camera hides its height profile.
BROADSIDE = 0.5
MIN_HEIGHT_STATIONS = 0.6  # share of the stations that must be readable to fit a profile


def heights_along(
    mask: np.ndarray,
    box: tuple[int, int, int, int],
    view: OrthoView,
    pose: np.ndarray,
    length: float,
) -> tuple[np.ndarray, np.ndarray]:
    """The side blob's height (pixels) at body stations of a fitted ``pose`` (9,): at each of
    :data:`HEIGHT_STATIONS` (M,) the vertical run of ``mask`` (h, w) 0/1 (the region ``box``
    of the frame) through the midline's projection, times cos(pitch) (a pitched body's
    column cuts it obliquely). Returns the stations (N,) where the body runs broadside
    enough (:data:`BROADSIDE`) and lies in the region, and their heights (N,)."""
    joints = joint_positions(pose[None], length)[0]  # (6, 3)
    points = np.stack([np.interp(HEIGHT_STATIONS, JOINT_STATIONS, joints[:, i])
                       for i in range(3)], axis=1)
    pixels = view.project(points) - (box[0], box[1])  # (M, 2) in the region
    # Columns per unit station against the body's whole length in pixels.
    run = np.gradient(pixels[:, 0], HEIGHT_STATIONS) / (length * view.pixels_per_metre)
    h, w = mask.shape
    cols, rows = np.floor(pixels).astype(int).T
    ok = (np.abs(run) >= BROADSIDE) & (cols >= 0) & (cols < w) & (rows >= 0) & (rows < h)
    heights = np.zeros(len(points))
    for i in np.flatnonzero(ok):
        column = mask[:, cols[i]]
        if not column[rows[i]]:
            ok[i] = False
            continue
        above = np.flatnonzero(column[: rows[i]] == 0)
        below = np.flatnonzero(column[rows[i]:] == 0)
        top = above[-1] + 1 if len(above) else 0
        bottom = rows[i] + (below[0] if len(below) else h - rows[i])
        heights[i] = bottom - top
    return HEIGHT_STATIONS[ok], heights[ok] * np.cos(pose[RZ])


def calibrate_height(
    shape: FishShape, stations: np.ndarray, heights_px: np.ndarray, ppm: float
) -> FishShape | None:
    """``shape`` with its height profile (``max_height``, ``tallest_at``, ``peduncle_height``,
    ``snout_height``) fitted to side-view heights (N,) pixels at stations (N,) (see
    :func:`heights_along`); None when too few stations could be read."""
    if len(stations) < MIN_HEIGHT_STATIONS * len(HEIGHT_STATIONS):
        return None
    height, peak, end, snout = fit_width_profile(stations, heights_px)
    return dataclasses.replace(
        shape, max_height=height / ppm, tallest_at=peak, peduncle_height=end,
        snout_height=snout,
    )

"""How well candidate poses match a frame (paper 3.3.3): V = J + W·K, its residual form for
least squares, and the normalised score a user reads.

- J: pixels where the model's body silhouette and the fish's blob differ.
- K: the edge mismatch in its continuous form: the distance (pixels) from each model outline
  point to the nearest image edge, summed along the outline.
- Residuals (for ``least_squares``): per outline point, the blob's signed distance (zero when
  the point lies on the blob's boundary) and ``sqrt(W)`` times the edge distance.
- Midline residuals (top view, when the blob's skeleton is given): the distance from points
  of the model's centre line to the skeleton, and from points of the skeleton to the model's
  centre line. The outline residuals alone are one-sided (each model point wants to lie on
  the blob's edge, wherever that is): a model wider than a larva's thin tail folds it back
  along the head's edge, where every outline point finds an edge and the tail goes unseen.
- Score: ``1 - IoU`` of model and blob, averaged over the views: 0 is a perfect overlap, 1 no
  overlap; it does not depend on the fish's size in pixels, so frames and videos compare.

All functions take poses ``(K, 9)`` radians and return one row per candidate.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aquarium.body.silhouette import BodyOutline
from aquarium.extract.foreground import Observation
from aquarium.views import OrthoView

# W: a pixel of edge distance at an outline point weighs 0.3 of a pixel of J. Fins and body
# texture draw edges inside the outline; with W = 1 they pulled the mid-body bends (test clips:
# bend RMSE 7.7° at W = 1, 5° without edges but G twice as far off, 0.3 between).
EDGE_WEIGHT = 0.3
# A pixel of midline distance weighs as a pixel of outline distance: the midline's 2 x 12
# points against the outline's ~50, enough to keep the model from folding, too few to pull it
# off the outline where the skeleton wanders (a fin, a blob's bulge).
MIDLINE_WEIGHT = 3.0
MIDLINE_POINTS = 12


@dataclass(frozen=True)
class ViewData:
    """One view of one frame: its mapping and what it shows."""

    view: OrthoView
    observation: Observation
    # (M, 2) frame pixels, evenly spaced: the blob's skeleton along the body (top view).
    midline: np.ndarray | None = None


def sample(image: np.ndarray, box: tuple[int, int, int, int], points: np.ndarray) -> np.ndarray:
    """Bilinear samples (...,) of ``image`` (h, w), the region ``box`` of a frame, at frame
    pixels ``points`` (..., 2); outside the region the border value plus the distance beyond
    it, so distances keep growing away from the fish."""
    x0, y0 = box[0], box[1]
    h, w = image.shape
    local = points - (x0 + 0.5, y0 + 0.5)  # pixel centres at integers
    clamped = np.clip(local, 0.0, (w - 1.001, h - 1.001))
    beyond = np.linalg.norm(local - clamped, axis=-1)
    c0 = clamped.astype(np.int64)
    f = clamped - c0
    cx, cy = c0[..., 0], c0[..., 1]
    fx, fy = f[..., 0], f[..., 1]
    top = image[cy, cx] * (1 - fx) + image[cy, cx + 1] * fx
    bottom = image[cy + 1, cx] * (1 - fx) + image[cy + 1, cx + 1] * fx
    return top * (1 - fy) + bottom * fy + beyond


def residuals(
    outline: BodyOutline, poses: np.ndarray, views: list[ViewData], length: float
) -> np.ndarray:
    """Least-squares residuals (K, R), pixels: per view and outline point the blob's signed
    distance, then ``sqrt(W)`` times the edge distance."""
    sections = outline.sections(poses, np.full(len(poses), length))  # shared by the views
    parts = []
    for data in views:
        points = outline.project(sections, data.view)
        obs = data.observation
        parts.append(sample(obs.sdf, obs.box, points))
        parts.append(np.sqrt(EDGE_WEIGHT) * sample(obs.edges, obs.box, points))
        if data.midline is not None:
            matrix, offset = data.view.affine
            centres = sections[..., 0, :] @ matrix.T + offset  # (K, S, 2)
            parts.append(MIDLINE_WEIGHT * midline_gaps(centres, data.midline))
    return np.concatenate(parts, axis=1)


def midline_gaps(centres: np.ndarray, skeleton: np.ndarray) -> np.ndarray:
    """(K, 2 * MIDLINE_POINTS) pixels: the distances from :data:`MIDLINE_POINTS` points of
    each model centre line (K, S, 2) to the skeleton polyline (M, 2) (its points evenly
    spaced), then from as many of the skeleton's points to each centre line."""
    picks = np.linspace(0, centres.shape[1] - 1, MIDLINE_POINTS).round().astype(int)
    along = skeleton[np.linspace(0, len(skeleton) - 1, MIDLINE_POINTS).round().astype(int)]
    to_skeleton = polyline_distance(centres[:, picks], skeleton[None])
    to_model = polyline_distance(np.broadcast_to(along, (len(centres),) + along.shape), centres)
    return np.concatenate([to_skeleton, to_model], axis=1)


def polyline_distance(points: np.ndarray, polylines: np.ndarray) -> np.ndarray:
    """Distances (K, N) from points (K, N, 2) to the polyline (K or 1, M, 2) of their row."""
    a, b = polylines[:, None, :-1], polylines[:, None, 1:]  # (K, 1, M-1, 2)
    ab = b - a
    ap = points[:, :, None] - a  # (K, N, M-1, 2)
    t = np.clip(np.sum(ap * ab, -1) / np.maximum(np.sum(ab * ab, -1), 1e-12), 0.0, 1.0)
    gap = ap - t[..., None] * ab
    return np.sqrt(np.min(np.sum(gap * gap, -1), axis=2))


def model_masks(
    outline: BodyOutline, poses: np.ndarray, data: ViewData, length: float
) -> np.ndarray:
    """Body masks (K, h, w) 0/1 of candidates in the observation's region."""
    return outline.masks(poses, data.view, data.observation.box, np.full(len(poses), length))


def evaluation(
    outline: BodyOutline, poses: np.ndarray, views: list[ViewData], length: float
) -> np.ndarray:
    """The paper's V = J + W·K (K,) for candidate poses (K, 9), summed over ``views``."""
    lengths = np.full(len(poses), length)
    total = np.zeros(len(poses))
    for data in views:
        obs = data.observation
        masks = model_masks(outline, poses, data, length)
        mismatch = np.count_nonzero(masks != obs.mask[None], axis=(1, 2))
        points = outline.polygons(poses, data.view, lengths)
        total += mismatch + EDGE_WEIGHT * sample(obs.edges, obs.box, points).sum(axis=1)
    return total


def score(outline: BodyOutline, pose: np.ndarray, views: list[ViewData], length: float) -> float:
    """``1 - IoU`` of the model in ``pose`` (9,) and the blob, averaged over ``views``."""
    losses = []
    for data in views:
        model = model_masks(outline, pose[None], data, length)[0] > 0
        blob = data.observation.mask > 0
        union = np.count_nonzero(model | blob)
        losses.append(1.0 - np.count_nonzero(model & blob) / max(union, 1))
    return float(np.mean(losses))

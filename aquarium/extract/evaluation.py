"""How well candidate poses match a frame (paper 3.3.3): V = J + W·K, its residual form for
least squares, and the normalised score a user reads.

- J: pixels where the model's body silhouette and the fish's blob differ.
- K: the edge mismatch in its continuous form: the distance (pixels) from each model outline
  point to the nearest image edge, summed along the outline.
- Residuals (for ``least_squares``): per outline point, the blob's signed distance (zero when
  the point lies on the blob's boundary) and ``sqrt(W)`` times the edge distance.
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


@dataclass(frozen=True)
class ViewData:
    """One view of one frame: its mapping and what it shows."""

    view: OrthoView
    observation: Observation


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
    return np.concatenate(parts, axis=1)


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

"""Drawing the ground-truth fish into an orthographic view with OpenCV (never GL).

Painter's algorithm: every visible quad is filled, farthest first, into a supersampled region
of interest around one fish; each fill writes the quad's index into an int32 image, so one
OpenCV call per quad suffices and the colours are looked up afterwards in one numpy step.
Averaging the supersampled colour and coverage down to the view's pixels anti-aliases the
outline, as a camera's pixels integrate the light that falls on them.
"""

from __future__ import annotations

import cv2
import numpy as np

from aquarium.groundtruth.fish import FIN, Quads
from aquarium.views import OrthoView

SUPERSAMPLE = 4  # sub-pixels per pixel along each axis
SHIFT = 4  # fractional bits of the fill coordinates
PAD = 2  # pixels around a fish's bounding box


def towards_camera(view: OrthoView) -> np.ndarray:
    """(3,) unit vector from the scene towards the camera of ``view``: the top camera looks
    down (along -y), the front camera through the front glass (along -z)."""
    return np.array([0.0, 1.0, 0.0]) if view.name == "top" else np.array([0.0, 0.0, 1.0])


def draw_quads(frame: np.ndarray, view: OrthoView, quads: Quads, colours: np.ndarray) -> None:
    """Draw ``quads`` with ``colours`` (Q, 3) RGB 0..255 into ``frame`` (H, W, 3) float32, in
    place, one fish at a time, the farthest fish first."""
    camera = towards_camera(view)
    depth = (quads.points.mean(axis=1) @ camera).astype(np.float64)
    facing = (quads.normals() @ camera > 0.0) | (quads.part == FIN)
    fish_ids = np.unique(quads.fish)
    fish_depth = [depth[quads.fish == k].mean() for k in fish_ids]
    for k in fish_ids[np.argsort(fish_depth, kind="stable")]:
        keep = np.flatnonzero((quads.fish == k) & facing)
        keep = keep[np.argsort(depth[keep], kind="stable")]
        _draw_one(frame, view.project(quads.points[keep]), colours[keep])


def _draw_one(frame: np.ndarray, corners: np.ndarray, colours: np.ndarray) -> None:
    """Fill quads (Q, 4, 2) image coordinates in the given order; composite over ``frame``."""
    h, w = frame.shape[:2]
    lo = np.floor(corners.reshape(-1, 2).min(axis=0)).astype(int) - PAD
    hi = np.ceil(corners.reshape(-1, 2).max(axis=0)).astype(int) + PAD
    x0, y0 = max(lo[0], 0), max(lo[1], 0)
    x1, y1 = min(hi[0], w), min(hi[1], h)
    if x1 <= x0 or y1 <= y0:
        return  # wholly outside the view
    ids = np.full(((y1 - y0) * SUPERSAMPLE, (x1 - x0) * SUPERSAMPLE), -1, dtype=np.int32)
    # A view pixel (c, r) covers [c, c + 1) with its centre at c + 0.5 (views.py); OpenCV puts
    # the centre of its pixel i at i, hence the half sub-pixel shift.
    sub = (corners - [x0, y0]) * SUPERSAMPLE - 0.5
    fixed = np.round(sub * (1 << SHIFT)).astype(np.int32)
    for index in range(len(fixed)):
        cv2.fillConvexPoly(ids, fixed[index], index, lineType=cv2.LINE_8, shift=SHIFT)
    palette = np.vstack([colours, np.zeros((1, 3), np.float32)]).astype(np.float32)
    covered = ids >= 0
    painted = palette[np.where(covered, ids, len(colours))]
    size = (x1 - x0, y1 - y0)
    colour = cv2.resize(painted, size, interpolation=cv2.INTER_AREA)
    alpha = cv2.resize(covered.astype(np.float32), size, interpolation=cv2.INTER_AREA)
    roi = frame[y0:y1, x0:x1]
    roi *= 1.0 - alpha[..., None]
    roi += colour

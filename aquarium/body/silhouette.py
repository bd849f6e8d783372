"""CPU silhouettes of the fish in the orthographic views, for matching against video.

The mask is filled from the triangles of a mesh level that face the camera (for a closed body
and double-sided fins they cover exactly what the renderer's orthographic camera covers), one
``cv2.fillConvexPoly`` per triangle with sub-pixel vertices: OpenCV's ``fillPoly`` fills
overlapping polygons by the even-odd rule, so triangles cannot be batched into one call.
OpenCV also fills every pixel a polygon's edge touches (half a pixel too much all round), so
the fill runs at twice the resolution in the fish's bounding box and is averaged down.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import cv2
import numpy as np

from aquarium.body.mesh import PART_BODY
from aquarium.views import OrthoView

if TYPE_CHECKING:
    from aquarium.body.model import FishModel

SUBPIXEL_BITS = 3  # cv2 fixed-point vertices: 1/8 of a fine pixel
SUPERSAMPLE = 2  # fine pixels per pixel, each way
# Coverage (of 255) that sets a pixel: above one half, because the fine fill still spills
# half a fine pixel over every edge (calibrated against the exact pixel-centre rule).
COVERAGE = 160
# Unit vector towards the camera of each view (DESIGN.md: top looks along -y, front along -z).
TOWARDS_CAMERA = {"top": np.array([0.0, 1.0, 0.0]), "front": np.array([0.0, 0.0, 1.0])}


def fill_mask(
    model: FishModel,
    pose: np.ndarray,
    view: OrthoView,
    length: float | None,
    fins: bool,
    level: int,
) -> np.ndarray:
    """Mask (h, w) uint8 0/255 of ``model`` in ``pose`` (9,) seen in ``view``."""
    pose = np.asarray(pose, dtype=np.float64).reshape(1, 9)
    lengths = None if length is None else np.array([float(length)])
    mesh = model.mesh(level)
    positions = mesh.positions(model.control_nets(pose, lengths)[0])  # (V, 3)
    triangles = mesh.triangles
    if not fins:
        triangles = triangles[mesh.part[triangles[:, 0]] == PART_BODY]
    corners = positions[triangles]  # (T, 3, 3)
    normal = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    facing = triangles[normal @ TOWARDS_CAMERA[view.name] > 0]
    w, h = view.size
    mask = np.zeros((h, w), dtype=np.uint8)
    pixels = view.project(positions)[np.unique(facing)] if len(facing) else np.zeros((0, 2))
    if len(pixels) == 0:
        return mask
    # Work in the fish's bounding box only, SUPERSAMPLE times finer.
    x0, y0 = np.maximum(np.floor(pixels.min(axis=0)).astype(int) - 1, 0)
    x1, y1 = np.minimum(np.ceil(pixels.max(axis=0)).astype(int) + 1, (w, h))
    if x1 <= x0 or y1 <= y0:
        return mask
    fine = np.zeros(((y1 - y0) * SUPERSAMPLE, (x1 - x0) * SUPERSAMPLE), dtype=np.uint8)
    # cv2 puts integer coordinates at (fine) pixel centres; OrthoView puts them at +0.5.
    corner = np.array([x0, y0], dtype=np.float64)
    scaled = ((view.project(positions) - corner) * SUPERSAMPLE - 0.5) * (1 << SUBPIXEL_BITS)
    fixed = np.round(scaled).astype(np.int32)[facing]  # (T, 3, 2)
    for triangle in fixed:
        cv2.fillConvexPoly(fine, triangle, 255, cv2.LINE_8, SUBPIXEL_BITS)
    # cv2 fills every pixel an edge touches; at SUPERSAMPLE× with a half-coverage threshold the
    # result matches the rasteriser's pixel-centre rule to a fraction of a pixel.
    coarse = cv2.resize(fine, (x1 - x0, y1 - y0), interpolation=cv2.INTER_AREA)
    mask[y0:y1, x0:x1] = np.where(coarse >= COVERAGE, 255, 0).astype(np.uint8)
    return mask


def outline(mask: np.ndarray) -> np.ndarray:
    """Boundary (M, 2) float64 (col, row) of the largest region of ``mask``, in OrthoView pixel
    coordinates (pixel centres at +0.5), counter-clockwise in the image; (0, 2) if empty."""
    contours, _ = cv2.findContours(mask, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
    if not contours:
        return np.zeros((0, 2))
    largest = max(contours, key=cv2.contourArea)
    return largest[:, 0, :].astype(np.float64) + 0.5

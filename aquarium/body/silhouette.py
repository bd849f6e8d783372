"""CPU silhouettes of the fish in the orthographic views, for matching against video.

The mask is filled from the triangles of a mesh level that face the camera (for a closed body
and double-sided fins they cover exactly what the renderer's orthographic camera covers), one
``cv2.fillConvexPoly`` per triangle with sub-pixel vertices: OpenCV's ``fillPoly`` fills
overlapping polygons by the even-odd rule, so triangles cannot be batched into one call.
OpenCV also fills every pixel a polygon's edge touches (half a pixel too much all round), so
the fill runs at twice the resolution in the fish's bounding box and is averaged down.

For matching many candidate poses a frame, :class:`BodyOutline` gives the body's outline
(fins left out) as one polygon per pose, batched over poses: the body's cross-section at each
parameter ``u`` is an exact ellipse (centre, scaled left and up half-axes, each a fixed
combination of the ring frames, see :mod:`aquarium.body.net`), and its silhouette boundary is
where each projected ellipse reaches furthest across the projected centre line. One matrix
product gives every section of every candidate; one ``cv2.fillPoly`` a candidate fills it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import cv2
import numpy as np

from aquarium.body import nurbs
from aquarium.body.mesh import PART_BODY
from aquarium.body.net import DEGREE_U, BodyNet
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


# Sections along the body of a BodyOutline polygon: cos-spaced, dense at the round snout and at
# the peduncle's end cap where the outline turns fastest.
OUTLINE_SECTIONS = 28
FILL_SHIFT = 4  # cv2 fixed-point bits for polygon vertices (1/16 pixel)
# cv2.fillPoly sets every pixel whose centre lies within half a pixel of the polygon (it rounds
# span ends instead of taking ceil/floor), so outlines are inset by half a pixel before filling.
FILL_INSET = 0.5


class BodyOutline:
    """Body outlines (fins left out) of one :class:`BodyNet` in an orthographic view.

    Parameters
    ----------
    net : the control-net layout (its shape gives the profiles).
    sections : cross-sections sampled along the body, snout to joint 7.
    """

    def __init__(self, net: BodyNet, sections: int = OUTLINE_SECTIONS):
        self.net = net
        u = 0.5 - 0.5 * np.cos(np.linspace(0.0, np.pi, sections))
        spans, values, derivatives = nurbs.basis_functions(net.knots_u, DEGREE_U, u)
        columns = (spans - DEGREE_U)[:, None] + np.arange(DEGREE_U + 1)
        basis = np.zeros((sections, net.n_rings))
        slope = np.zeros((sections, net.n_rings))
        np.put_along_axis(basis, columns, values, axis=1)
        np.put_along_axis(slope, columns, derivatives, axis=1)
        frames = net.frame_map.reshape(net.n_rings, 3, 13)
        # Rows per section: centre, d centre / du, scaled left half-axis, scaled up half-axis.
        self.u = u
        self._map = np.stack(
            [basis @ frames[:, 0], slope @ frames[:, 0], basis @ frames[:, 1],
             basis @ frames[:, 2]],
            axis=1,
        ).reshape(4 * sections, 13)

    def scaled(self, width: float = 1.0, height: float = 1.0) -> BodyOutline:
        """The outline of the same body ``width`` times as wide and ``height`` times as tall
        (the ring half-axes are linear in the profiles, so this is exact and needs no new
        net fit)."""
        out = object.__new__(BodyOutline)
        out.net, out.u = self.net, self.u
        rows = self._map.reshape(len(self.u), 4, 13).copy()
        rows[:, 2] *= width
        rows[:, 3] *= height
        out._map = rows.reshape(-1, 13)
        return out

    @property
    def n_points(self) -> int:
        """Vertices of one outline polygon."""
        return 2 * len(self.u) - 2

    def sections(self, poses: np.ndarray, lengths: np.ndarray | None = None) -> np.ndarray:
        """World sections (K, S, 4, 3), metres: centre, its u-derivative, the scaled left and
        up half-axes of each of the S cross-sections, for poses (K, 9) radians and optional
        body lengths (K,) metres."""
        basis = self.net.pose_basis(poses, lengths)  # (K, 13, 3)
        return (self._map @ basis).reshape(len(basis), len(self.u), 4, 3)

    def polygons(
        self,
        poses: np.ndarray,
        view: OrthoView,
        lengths: np.ndarray | None = None,
        inset: float = 0.0,
    ) -> np.ndarray:
        """Outline polygons (K, P, 2) float64 in ``view``'s pixels (col, row; pixel centres at
        +0.5): down the fish's one side from the snout to joint 7, back up the other.
        ``inset`` pixels pulls both sides towards the centre line (see :meth:`masks`)."""
        return self.project(self.sections(poses, lengths), view, inset)

    def project(self, sections: np.ndarray, view: OrthoView, inset: float = 0.0) -> np.ndarray:
        """The outline polygons (K, P, 2) of :meth:`sections` (K, S, 4, 3) in ``view`` (see
        :meth:`polygons`); one set of sections serves every view."""
        matrix, offset = view.affine
        flat = sections @ matrix.T  # (K, S, 4, 2)
        centre = flat[..., 0, :] + offset
        tangent, a, b = flat[..., 1, :], flat[..., 2, :], flat[..., 3, :]
        normal = np.stack([-tangent[..., 1], tangent[..., 0]], axis=-1)
        normal /= np.maximum(np.linalg.norm(normal, axis=-1, keepdims=True), 1e-12)
        # The point of the ellipse c + a cos t + b sin t furthest along n.
        an = np.sum(a * normal, axis=-1, keepdims=True)
        bn = np.sum(b * normal, axis=-1, keepdims=True)
        reach = np.sqrt(an**2 + bn**2)
        safe = np.maximum(reach, 1e-12)
        extreme = (an * a + bn * b) * (np.maximum(reach - inset, 0.0) / safe**2)
        one_side = centre + extreme
        other_side = centre - extreme
        # The end sections have zero radius: snout and joint 7 appear once.
        return np.concatenate([one_side, other_side[:, -2:0:-1]], axis=1)

    def masks(
        self,
        poses: np.ndarray,
        view: OrthoView,
        box: tuple[int, int, int, int],
        lengths: np.ndarray | None = None,
    ) -> np.ndarray:
        """Body masks (K, y1 - y0, x1 - x0) uint8 0/1 of poses (K, 9) in the image box
        ``(x0, y0, x1, y1)`` of ``view``: a pixel is set where the body covers its centre."""
        return fill_polygons(self.polygons(poses, view, lengths, inset=FILL_INSET), box)


def fill_polygons(polygons: np.ndarray, box: tuple[int, int, int, int]) -> np.ndarray:
    """Masks (K, y1 - y0, x1 - x0) uint8 0/1 of ``polygons`` (K, P, 2) pixels (OrthoView
    coordinates) inside the image box ``(x0, y0, x1, y1)``: cv2's fill, which also sets pixels
    whose centre is within half a pixel outside the polygon (see :data:`FILL_INSET`)."""
    x0, y0, x1, y1 = box
    out = np.zeros((len(polygons), y1 - y0, x1 - x0), dtype=np.uint8)
    # cv2 puts integer coordinates at pixel centres, OrthoView at +0.5.
    fixed = np.round((polygons - (x0 + 0.5, y0 + 0.5)) * (1 << FILL_SHIFT)).astype(np.int32)
    for mask, polygon in zip(out, fixed, strict=True):
        cv2.fillPoly(mask, [polygon], 1, cv2.LINE_8, FILL_SHIFT)
    return out

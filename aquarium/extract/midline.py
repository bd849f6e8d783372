"""The first-frame midline (paper 3.3.2): the blob's skeleton, its longest path, which end is
the head, and the 9-parameter pose that puts the model's joints on it.

Pixel points are (col, row) in OrthoView coordinates (a pixel's centre at +0.5); world points
in the top view's plane are (x, z) metres.
"""

from __future__ import annotations

import cv2
import numpy as np
import scipy.sparse
import scipy.sparse.csgraph

from aquarium.body.skeleton import JOINT_STATIONS
from aquarium.extract.foreground import exact_distance
from aquarium.pose import wrap_angle
from aquarium.views import OrthoView

SMOOTHING_PX = 5  # moving-average window along the skeleton path (pixels of path)
CROSS_STEP = 0.25  # pixels between samples across the path when measuring widths
HEAD_SHARE = 0.35  # the fraction of the midline at each end whose widths are compared
# A head this much wider (log ratio) than the tail end, or a move of this fraction of the body
# length along the axis, counts as one full vote for that end.
WIDTH_VOTE = 0.15
MOTION_VOTE = 0.1


def skeleton_path(mask: np.ndarray) -> np.ndarray:
    """The longest path (M, 2) float64 pixels through the thinned ``mask`` (h, w) 0/1,
    smoothed and extended along its end directions to the blob's boundary; (0, 2) when the
    skeleton has fewer than 3 pixels."""
    skeleton = cv2.ximgproc.thinning(mask * 255)
    rows, cols = np.nonzero(skeleton)
    n = len(rows)
    if n < 3:
        return np.zeros((0, 2))
    index = np.full(mask.shape, -1, dtype=np.int64)
    index[rows, cols] = np.arange(n)
    h, w = mask.shape
    sources, targets, weights = [], [], []
    for dr, dc in ((0, 1), (1, -1), (1, 0), (1, 1)):
        r2, c2 = rows + dr, cols + dc
        ok = (r2 >= 0) & (r2 < h) & (c2 >= 0) & (c2 < w)
        neighbour = np.full(n, -1)
        neighbour[ok] = index[r2[ok], c2[ok]]
        linked = neighbour >= 0
        sources.append(np.flatnonzero(linked))
        targets.append(neighbour[linked])
        weights.append(np.full(linked.sum(), np.hypot(dr, dc)))
    graph = scipy.sparse.coo_matrix(
        (np.concatenate(weights), (np.concatenate(sources), np.concatenate(targets))),
        shape=(n, n),
    ).tocsr()
    # The longest shortest path of a tree-like skeleton: farthest from anywhere, then farthest
    # from that (exact for a tree, the main axis for a skeleton with small loops), in the
    # skeleton's largest piece (a fin's tip may thin to a separate speck).
    _, piece = scipy.sparse.csgraph.connected_components(graph, directed=False)
    seed = int(np.flatnonzero(piece == np.argmax(np.bincount(piece)))[0])
    first = scipy.sparse.csgraph.dijkstra(graph, directed=False, indices=seed)
    start = int(np.argmax(np.where(np.isfinite(first), first, -1)))
    dist, previous = scipy.sparse.csgraph.dijkstra(
        graph, directed=False, indices=start, return_predecessors=True
    )
    end = int(np.argmax(np.where(np.isfinite(dist), dist, -1)))
    order = [end]
    while order[-1] != start:
        order.append(int(previous[order[-1]]))
    path = np.stack([cols[order], rows[order]], axis=1).astype(np.float64) + 0.5
    path = _smooth(path, SMOOTHING_PX)
    return _extend_to_boundary(path, mask)


def _smooth(path: np.ndarray, window: int) -> np.ndarray:
    if len(path) <= window:
        return path
    kernel = np.ones(window) / window
    padded = np.concatenate([np.repeat(path[:1], window // 2, 0), path,
                             np.repeat(path[-1:], window // 2, 0)])
    smooth = np.stack([np.convolve(padded[:, i], kernel, mode="valid") for i in range(2)], 1)
    smooth[0], smooth[-1] = path[0], path[-1]
    return smooth


def _extend_to_boundary(path: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """Thinning stops about half a width short of each tip: walk on along the end directions
    while the mask continues."""
    h, w = mask.shape
    ends = []
    back = min(4, len(path) - 1)
    for tip, behind in ((path[0], path[back]), (path[-1], path[-1 - back])):
        direction = tip - behind
        norm = np.linalg.norm(direction)
        if norm == 0:
            ends.append(tip)
            continue
        direction /= norm
        point = tip.copy()
        for _ in range(int(max(h, w))):
            following = point + 0.5 * direction
            c, r = int(following[0]), int(following[1])
            if not (0 <= c < w and 0 <= r < h) or not mask[r, c]:
                break
            point = following
        ends.append(point)
    return np.concatenate([ends[0][None], path, ends[1][None]])


def arc_length(path: np.ndarray) -> np.ndarray:
    """Cumulative length (M,) along a polyline (M, 2), starting at 0."""
    return np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(path, axis=0), axis=1))])


def widths_along(mask: np.ndarray, path: np.ndarray) -> np.ndarray:
    """The blob's full width (M,) pixels at each point of ``path`` (M, 2): the length of the
    mask's run across the path (along its normal, sampled every :data:`CROSS_STEP` px), so a
    line n pixels across is n wide whether the path runs through a pixel's centre or between
    two (a distance transform alone reads a line 2 pixels wide as 1 or 3, and a fin line is
    told from the peduncle by its width); at most twice the distance from the point's pixel
    to the nearest background pixel, so a fin the run crosses into (a pectoral) does not
    count."""
    if len(path) < 2:
        return np.zeros(len(path))
    inside = exact_distance(mask)
    h, w = mask.shape
    cols = np.clip(path[:, 0].astype(int), 0, w - 1)
    rows = np.clip(path[:, 1].astype(int), 0, h - 1)
    tangent = np.gradient(path, axis=0)
    tangent /= np.maximum(np.linalg.norm(tangent, axis=1, keepdims=True), 1e-12)
    normal = np.stack([-tangent[:, 1], tangent[:, 0]], axis=1)
    # No run across is longer than twice the deepest inside distance, where it is capped.
    steps = np.arange(0.5 * CROSS_STEP, float(inside.max()) + 1.0, CROSS_STEP)
    width = np.zeros(len(path))
    for sign in (1.0, -1.0):
        points = path[:, None, :] + sign * steps[None, :, None] * normal[:, None, :]
        c, r = np.floor(points).astype(int).transpose(2, 0, 1)
        within = (c >= 0) & (c < w) & (r >= 0) & (r < h)
        within[within] = mask[r[within], c[within]] > 0
        out = ~within
        first_out = np.where(out.any(axis=1), out.argmax(axis=1), len(steps))
        width += first_out * CROSS_STEP
    return np.minimum(width, 2.0 * inside[rows, cols])


def head_vote(path: np.ndarray, widths: np.ndarray, motion: np.ndarray | None = None) -> float:
    """Evidence (float) that ``path[0]`` is the head end: positive for the start, negative for
    the end. The width vote: heads are wider than tails. The motion vote: fish move head
    first, so a displacement ``motion`` (2,) pixels (between this frame and a later one) along
    the axis towards ``path[0]`` points at the head. Each vote is clipped to [-1, 1]."""
    s = arc_length(path)
    length = s[-1]
    if length <= 0:
        return 0.0
    front = widths[s <= HEAD_SHARE * length]
    back = widths[s >= (1 - HEAD_SHARE) * length]
    width_vote = np.log((front.mean() + 0.5) / (back.mean() + 0.5)) / WIDTH_VOTE
    vote = float(np.clip(width_vote, -1.0, 1.0))
    if motion is not None:
        axis = (path[0] - path[-1]) / length
        vote += float(np.clip(np.dot(motion, axis) / (MOTION_VOTE * length), -1.0, 1.0))
    return vote


def points_at(path: np.ndarray, distances: np.ndarray) -> np.ndarray:
    """Points (J, 2) at arc-length ``distances`` (J,) along ``path`` (M, 2); beyond the ends
    the end segments are extended straight."""
    s = arc_length(path)
    out = np.empty((len(distances), 2))
    for i in range(2):
        out[:, i] = np.interp(distances, s, path[:, i])
    for side, beyond in ((0, distances < 0), (-1, distances > s[-1])):
        if beyond.any():
            a, b = (path[0], path[1]) if side == 0 else (path[-1], path[-2])
            step = a - b
            step /= max(np.linalg.norm(step), 1e-12)
            over = np.where(side == 0, -distances[beyond], distances[beyond] - s[-1])
            out[beyond] = a + over[:, None] * step
    return out


def top_pixels_to_world(view: OrthoView, pixels: np.ndarray) -> np.ndarray:
    """Top-view pixels (..., 2) -> world (x, z) metres (..., 2)."""
    matrix, offset = view.affine
    scale = np.array([matrix[0, 0], matrix[1, 2]])
    return (np.asarray(pixels, dtype=np.float64) - offset) / scale


def pose_from_midline(midline: np.ndarray, length: float, gy: float, rz: float = 0.0):
    """The pose (9,) radians whose joints lie on ``midline`` (M, 2) world (x, z) metres, head
    first, for body length ``length`` metres: joints at the stations 0, 2, 3, 4, 5, 7 sevenths
    along it, G at joint 2, heading from the head link, bends from the links' turns."""
    joints = points_at(midline, JOINT_STATIONS * length)  # (6, 2)
    forward = joints[:-1] - joints[1:]  # each link pointing towards the snout
    # A world direction (x, z) has heading atan2(-z, x) (ry turns +x towards -z).
    psi = np.arctan2(-forward[:, 1], forward[:, 0])
    ry = psi[0]
    theta = wrap_angle(ry - psi)  # cumulative bends of the links (0 for the head)
    bends = wrap_angle(np.diff(theta))
    return np.array([joints[1, 0], gy, joints[1, 1], wrap_angle(ry), rz, *bends])

"""Fins as thin double-sided plates, expressed in the body's control net (paper 3.2.2).

Every fin vertex, and its two in-plane tangents, is a fixed linear combination of control-net
points, exactly like a body vertex, so one vertex shader draws the whole fish. The combination
comes from the *ring frames*: ring ``r`` has centre ``(P[r,0] + P[r,4]) / 2``, left axis
``(P[r,0] - P[r,4]) / (2 a_r)`` and up axis ``(P[r,2] - P[r,6]) / (2 b_r)``. A fin point is
given in body coordinates ``(s, y, z)``: station ``s`` (fraction of L; beyond 1 behind joint 7),
height ``y`` along up and offset ``z`` along left (metres at ``shape.length``); it is placed by
interpolating, linearly in ``s``, the frames of two rings — 8 terms. Fins along the midline
(dorsal, anal) take the two rings around each vertex's own station, so they bend with the body.
A fin with an ``anchor`` takes, for all its vertices, the two rings around the anchor station,
extrapolated beyond them where the fin reaches out; those two rings lie on one rigid link, so
the fin moves rigidly with that link: the caudal fin with the tail link, the pectoral fins with
the head (the shoulder girdle is part of the skull), the pelvic fins with the mid-body link.

A fin is a strip between a base polyline (inside the body, so the seam is hidden) and an outer
polyline, both parametrised by ``t`` in [0, 1]. The outline is where the detail goes: the outer
edge has more segments than the base (a fan's base may be a single point), and the strip is
zipped between the two in order of ``t``, so ``m`` base and ``n`` outer segments cost
``m + n`` triangles a side. Each triangle is emitted twice, once per side, with the winding
reversed and the tangent pair swapped so that the normal flips: with back-face culling, one
draw call shows both sides.

The carp's fins (:func:`carp_fins`):

- pectoral pair: fans (a short base low on the flank just behind the gill cover, rays spreading
  to a rounded edge), held out sideways and back at about 40° from the body axis and angled
  down, the fin plane rolled towards the horizontal so it shows from the side and from below;
- pelvic pair: smaller fans on the belly under the front of the dorsal fin;
- dorsal: a long base from 0.35 to 0.65 L, tallest at its front, the margin falling to the rear;
- anal: short, near the tail underside, tallest at its front;
- caudal: deeply forked, about 0.25 L long behind joint 7 and as tall as the body is deep, the
  lobes pointed and splayed a little to either side.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from aquarium.body.net import BodyNet
from aquarium.body.shape import FishShape

CAUDAL_SPLAY = 0.035  # sideways offset of the caudal lobe tips, fraction of L
CAUDAL_REACH = 0.255  # lobe tips behind joint 7, fraction of L
CAUDAL_NOTCH = 0.12  # the fork's notch (the midline trailing edge) behind joint 7, fraction of L
CAUDAL_SPAN = 1.0  # lobe tip to lobe tip, in units of the body's maximum height
PECTORAL_SWEEP = np.radians(38.0)  # mean ray from the body axis (backwards), seen from above
PECTORAL_DROOP = np.radians(25.0)  # mean ray below the horizontal
PECTORAL_ROLL = np.radians(48.0)  # fin plane from the vertical towards the horizontal
PELVIC_SWEEP = np.radians(30.0)
PELVIC_DROOP = np.radians(35.0)
PELVIC_ROLL = np.radians(45.0)
# (base, outer) segments of each fin's strip per detail, fine to coarse: the outline gets the
# vertices. In all 132, 80, 48 and 30 triangles (both sides) at details 0..3.
CAUDAL_SEGMENTS = ((4, 16), (2, 8), (1, 4), (1, 2))
DORSAL_SEGMENTS = ((4, 12), (2, 6), (1, 3), (1, 1))
ANAL_SEGMENTS = ((2, 6), (1, 3), (1, 2), (1, 1))
PECTORAL_SEGMENTS = ((2, 4), (1, 4), (1, 3), (0, 2))  # rounded fans: 5, 5, 4, 3 ray tips
PELVIC_SEGMENTS = ((1, 4), (1, 3), (0, 2), (0, 2))

# Body coordinates (s, y, z) of the points of a fin edge for parameters t (n,) in [0, 1].
EdgeFunction = Callable[[np.ndarray], np.ndarray]


@dataclass(frozen=True)
class Fin:
    """One fin plate: ``base(t)`` and ``outer(t)`` give (n, 3) body coordinates for t (n,).

    ``anchor``: None for a fin that rides on the rings around each vertex's station, or the
    station whose two surrounding rings (on one link) carry the whole fin rigidly."""

    name: str
    base: EdgeFunction
    outer: EdgeFunction
    segments: tuple[tuple[int, int], ...]  # (base, outer) segments, detail 0 (fine) .. 3
    anchor: float | None = None


@dataclass(frozen=True)
class FinArrays:
    """Fin vertices as control-net combinations (V, 8) and triangles (T, 3) into them.

    ``owner`` (V,) int: the fin (position in the tessellated tuple) each vertex belongs to;
    each fin's vertices are contiguous, its first side then its second."""

    index: np.ndarray
    weight: np.ndarray
    weight_d1: np.ndarray
    weight_d2: np.ndarray
    uv: np.ndarray
    triangles: np.ndarray
    owner: np.ndarray


def _edge(s, y, z) -> np.ndarray:
    """Stack broadcast station, height and offset arrays into body coordinates (n, 3)."""
    s = np.asarray(s, dtype=np.float64)
    return np.stack(np.broadcast_arrays(s, y, z), axis=-1)


def forked_caudal(shape: FishShape) -> Fin:
    """The caudal fin: from a vertical base inside the peduncle to a forked trailing edge.

    ``t`` runs from the lower lobe tip (0) through the fork's notch (1/2) to the upper lobe tip
    (1). The trailing edge of each lobe is ``notch + (reach - notch) |q|^1.4`` behind joint 7
    (q = 2t - 1): slightly concave, so the notch is rounded and the lobes end in points."""
    length, h = shape.length, shape.height
    half_span = 0.5 * CAUDAL_SPAN * shape.max_height
    base_station = 0.975

    def base(t):
        q = 2 * t - 1
        return _edge(np.full_like(q, base_station), q * 0.45 * h(base_station), 0.0)

    def outer(t):
        q = 2 * t - 1
        behind = CAUDAL_NOTCH + (CAUDAL_REACH - CAUDAL_NOTCH) * np.abs(q) ** 1.4
        # The lobes splay a little to either side, as a carp's do, so the fin is not a flat
        # plate: seen from straight above it still shows (a flat vertical plate would not).
        return _edge(1.0 + behind, q * half_span, q * CAUDAL_SPLAY * length)

    return Fin("caudal", base, outer, CAUDAL_SEGMENTS, anchor=1.0)


def median_fin(
    name: str,
    shape: FishShape,
    span: tuple[float, float],
    heights: tuple[float, float],
    lean: float,
    below: bool,
    segments: tuple[tuple[int, int], ...],
) -> Fin:
    """A fin on the back (or, ``below``, the belly) midline with rays leaning back.

    ``span`` (start, end) stations of the base; ``heights`` (front, rear) ray lengths as
    fractions of L; ``lean`` radians from the vertical. The margin falls from the front ray to
    the rear one as ``(1 - t)^2``: the front is a tall point, the rear a low trailing edge.
    ``t`` runs from the front (0) to the rear (1) of the base."""
    length, h = shape.length, shape.height
    sign = -1.0 if below else 1.0
    front, rear = heights

    def stations(t):
        return span[0] + (span[1] - span[0]) * t

    def base(t):
        s = stations(t)
        return _edge(s, sign * 0.38 * h(s), 0.0)

    def outer(t):
        s = stations(t)
        ray = length * (rear + (front - rear) * np.clip(1.0 - t, 0.0, None) ** 2)
        return _edge(
            s + ray * np.sin(lean) / length, sign * (0.5 * h(s) + ray * np.cos(lean)), 0.0
        )

    return Fin(name, base, outer, segments)


def paired_fan(
    name: str,
    shape: FishShape,
    root: tuple[float, float],
    sweep: float,
    droop: float,
    roll: float,
    spread: float,
    reach: float,
    base_length: float,
    side: float,
    anchor: float,
    segments: tuple[tuple[int, int], ...],
) -> Fin:
    """A paired fin shaped as a fan: rays from a short base to a rounded edge.

    ``root`` (station, angle around the body from the flank's equator, radians, negative
    downwards) places the base's middle just inside the body surface. The mean ray points
    ``sweep`` radians out from the body axis (backwards, seen from above) and ``droop`` below
    the horizontal; the fin plane contains it and is rolled ``roll`` radians about it from the
    vertical towards the horizontal (leading edge forwards and out). The rays spread over
    ``±spread`` radians; the longest, ``reach`` (fraction of L), is three quarters of the way
    towards the leading edge, the trailing ray about half as long. ``base_length`` fraction of
    L. ``side`` +1 for the left fin, -1 for its mirror image on the right. ``t`` runs from the
    trailing ray (0) to the leading ray (1)."""
    length = shape.length
    station, angle = root
    # Base middle on the ellipse of the cross-section, pulled 10 % inwards to hide the seam.
    y0 = 0.9 * 0.5 * shape.height(station) * np.sin(angle)
    z0 = 0.9 * 0.5 * shape.width(station) * np.cos(angle)
    # Directions in (back, up, out) metres; right-handed: cross(back, up) = out (the left).
    ray = np.array(
        [np.cos(droop) * np.cos(sweep), -np.sin(droop), np.cos(droop) * np.sin(sweep)]
    )
    vertical = np.array([0.0, 1.0, 0.0]) - ray[1] * ray
    vertical /= np.linalg.norm(vertical)
    horizontal = np.cross(ray, vertical)  # forwards and out
    lateral = np.cos(roll) * vertical + np.sin(roll) * horizontal  # towards the leading edge

    def body(offsets: np.ndarray) -> np.ndarray:
        """(n, 3) offsets (back, up, out) metres from the base middle -> body coordinates."""
        return _edge(
            station + offsets[:, 0] / length, y0 + offsets[:, 1], side * (z0 + offsets[:, 2])
        )

    def base_offsets(t):
        return np.outer((t - 0.5) * base_length * length, lateral)

    def base(t):
        return body(base_offsets(t))

    def outer(t):
        # Ray lengths 0.55, 1 and 0.95 (× reach) at t = 0, 3/4 and 1: a rounded fan.
        rays = reach * length * (0.55 + 1.2 * t - 0.8 * t**2)
        alpha = (2 * t - 1) * spread
        directions = np.outer(np.cos(alpha), ray) + np.outer(np.sin(alpha), lateral)
        return body(base_offsets(t) + directions * rays[:, None])

    return Fin(name, base, outer, segments, anchor=anchor)


def carp_fins(net: BodyNet) -> tuple[Fin, ...]:
    """The default fin set, sized from the body: caudal (forked), dorsal, anal, and the
    pectoral and pelvic pairs (left then right, mirror images). Lengths are fractions of L,
    heights follow the body's height profile."""
    shape = net.shape
    fins = [
        forked_caudal(shape),
        median_fin("dorsal", shape, (0.35, 0.65), (0.125, 0.04), np.radians(28.0), False,
                   DORSAL_SEGMENTS),
        median_fin("anal", shape, (0.72, 0.80), (0.11, 0.035), np.radians(35.0), True,
                   ANAL_SEGMENTS),
    ]
    for side, name in ((1.0, "left"), (-1.0, "right")):
        fins.append(
            paired_fan(f"pectoral_{name}", shape, (0.295, np.radians(-40.0)), PECTORAL_SWEEP,
                       PECTORAL_DROOP, PECTORAL_ROLL, np.radians(32.0), 0.19, 0.045, side,
                       anchor=0.3, segments=PECTORAL_SEGMENTS)
        )
        fins.append(
            paired_fan(f"pelvic_{name}", shape, (0.445, np.radians(-65.0)), PELVIC_SWEEP,
                       PELVIC_DROOP, PELVIC_ROLL, np.radians(28.0), 0.13, 0.035, side,
                       anchor=0.45, segments=PELVIC_SEGMENTS)
        )
    return tuple(fins)


def _ring_pair(net: BodyNet, s: np.ndarray, anchor: float | None):
    """The two rings carrying points at stations ``s`` (N,): (lo, hi) ring numbers (N,) each,
    their stations' spacing (N,) and the interpolation fraction ``f`` (N,) (outside [0, 1]
    where an anchored fin reaches beyond its rings)."""
    rings = np.flatnonzero((net.half_width > 0) & (net.half_height > 0))
    stations = net.stations[rings]
    at = s if anchor is None else np.full_like(s, anchor)
    pick = np.clip(np.searchsorted(stations, at, side="right") - 1, 0, len(rings) - 2)
    lo, hi = rings[pick], rings[pick + 1]
    if anchor is not None and net.links[lo[0]] != net.links[hi[0]]:
        raise ValueError(f"the rings around anchor station {anchor} lie on different links")
    spacing = stations[pick + 1] - stations[pick]
    return lo, hi, spacing, (s - stations[pick]) / spacing


def frame_coefficients(
    net: BodyNet,
    points: np.ndarray,
    directions: np.ndarray | None = None,
    anchor: float | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Control-net combination of body-coordinate points (N, 3) = (s, y, z).

    Returns ``index`` (N, 8) into the flattened net and ``weight`` (N, 8): the point is
    ``Σ weight · P[index]``. With ``directions`` (N, 3) the weights are instead those of the
    derivative of that map along each direction (a tangent vector; weights sum to 0).
    ``anchor``: see :class:`Fin`.
    """
    s, y, z = points.T
    lo, hi, spacing, f = _ring_pair(net, s, anchor)
    g_lo, g_hi = 1.0 - f, f
    if directions is None:
        dg_lo = dg_hi = np.zeros_like(f)
        dy = dz = np.zeros_like(f)
    else:
        ds, dy, dz = directions.T
        dg_lo, dg_hi = -ds / spacing, ds / spacing
    index = np.empty((len(s), 8), dtype=np.int64)
    weight = np.empty((len(s), 8))
    for slot, (ring, g, dg) in enumerate(((lo, g_lo, dg_lo), (hi, g_hi, dg_hi))):
        a, b = net.half_width[ring], net.half_height[ring]
        # centre ± z·left and ± y·up, from the ring's points on the left/right and back/belly.
        value = np.stack([0.5 + z / (2 * a), 0.5 - z / (2 * a), y / (2 * b), -y / (2 * b)], -1)
        cols = slice(4 * slot, 4 * slot + 4)
        index[:, cols] = net.point_index(ring[:, None], np.array([0, 4, 2, 6]))
        if directions is None:
            weight[:, cols] = g[:, None] * value
        else:
            rate = np.stack([dz / (2 * a), -dz / (2 * a), dy / (2 * b), -dy / (2 * b)], -1)
            weight[:, cols] = dg[:, None] * value + g[:, None] * rate
    return index, weight


def zipped_strip(base_t: np.ndarray, outer_t: np.ndarray) -> np.ndarray:
    """Triangles (m + n, 3) between a base polyline at parameters ``base_t`` (m + 1,) and an
    outer one at ``outer_t`` (n + 1,), both increasing; vertex ``i`` is base point ``i``,
    vertex ``m + 1 + j`` outer point ``j``. Walking both in order of ``t``, each triangle
    advances one of them: ``(b_i, b_i+1, o_j)`` or ``(b_i, o_j+1, o_j)``, counter-clockwise
    seen from the side of ``cross(d/dt, outer - base)``."""
    first_outer = len(base_t)
    i = j = 0
    triangles = []
    while i < len(base_t) - 1 or j < len(outer_t) - 1:
        # The outer edge advances while its next point comes strictly before the base's.
        if i == len(base_t) - 1 or (j < len(outer_t) - 1 and outer_t[j + 1] < base_t[i + 1]):
            triangles.append((i, first_outer + j + 1, first_outer + j))
            j += 1
        else:
            triangles.append((i, i + 1, first_outer + j))
            i += 1
    return np.array(triangles, dtype=np.int64)


def strip_parameters(segments: int) -> np.ndarray:
    """Parameters ``t`` of an edge of ``segments`` equal segments; none: its middle only."""
    return np.array([0.5]) if segments == 0 else np.linspace(0.0, 1.0, segments + 1)


def fin_arrays(net: BodyNet, fins: tuple[Fin, ...], detail: int) -> FinArrays:
    """Tessellate ``fins`` at ``detail`` (0 fine .. 3 coarse) into double-sided triangles."""
    parts = []
    offset = 0
    for number, fin in enumerate(fins):
        base_segments, outer_segments = fin.segments[min(detail, len(fin.segments) - 1)]
        t_base, t_outer = strip_parameters(base_segments), strip_parameters(outer_segments)
        t = np.concatenate([t_base, t_outer])
        on_base = np.arange(len(t)) < len(t_base)
        base, outer = fin.base(t), fin.outer(t)
        # Tangent along the edge by central differences of the edge functions (they are
        # smooth), the other from base to outer at the same t.
        eps = 1e-4
        along = np.where(
            on_base[:, None],
            (fin.base(t + eps) - fin.base(t - eps)) / (2 * eps),
            (fin.outer(t + eps) - fin.outer(t - eps)) / (2 * eps),
        )
        points = np.where(on_base[:, None], base, outer)
        across = outer - base
        uv = np.stack([t, np.where(on_base, 0.0, 1.0)], axis=-1)
        index, weight = frame_coefficients(net, points, anchor=fin.anchor)
        _, w_along = frame_coefficients(net, points, along, fin.anchor)
        _, w_across = frame_coefficients(net, points, across, fin.anchor)
        front = zipped_strip(t_base, t_outer)
        n = len(t)
        # Side one: tangents (along, across); side two: reversed winding, tangents swapped.
        owner = np.full(n, number)
        parts.append((index, weight, w_along, w_across, uv, front + offset, owner))
        parts.append((index, weight, w_across, w_along, uv, front[:, ::-1] + offset + n, owner))
        offset += 2 * n
    index = np.concatenate([p[0] for p in parts])
    return FinArrays(
        index=index,
        weight=np.concatenate([p[1] for p in parts]),
        weight_d1=np.concatenate([p[2] for p in parts]),
        weight_d2=np.concatenate([p[3] for p in parts]),
        uv=np.concatenate([p[4] for p in parts]),
        triangles=np.concatenate([p[5] for p in parts]),
        owner=np.concatenate([p[6] for p in parts]),
    )

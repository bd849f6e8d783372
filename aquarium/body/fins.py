"""Fins as thin double-sided plates, expressed in the body's control net (paper 3.2.2).

Every fin vertex, and its two in-plane tangents, is a fixed linear combination of control-net
points, exactly like a body vertex, so one vertex shader draws the whole fish. The combination
comes from the *ring frames*: ring ``r`` has centre ``(P[r,0] + P[r,4]) / 2``, left axis
``(P[r,0] - P[r,4]) / (2 a_r)`` and up axis ``(P[r,2] - P[r,6]) / (2 b_r)``. A fin point is
given in body coordinates ``(s, y, z)``: station ``s`` (fraction of L; beyond 1 behind joint 7),
height ``y`` along up and offset ``z`` along left (metres at ``shape.length``); it is placed by
interpolating, linearly in ``s``, the frames of the two rings around ``s`` — 8 terms. Behind
joint 7 the last two rings, both on the rigid tail link, are extrapolated, so the caudal fin
moves rigidly with the tail link.

A fin is a strip between a base polyline (inside the body, so the seam is hidden) and an outer
polyline, ``k`` quads long. Each triangle is emitted twice, once per side, with the winding
reversed and the tangent pair swapped so that the normal flips: with back-face culling, one
draw call shows both sides.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from aquarium.body.net import BodyNet

CAUDAL_SPLAY = 0.035  # sideways offset of the caudal lobe tips, fraction of L

# Body coordinates (s, y, z) of the points of a fin edge for parameters t (n,) in [0, 1].
EdgeFunction = Callable[[np.ndarray], np.ndarray]


@dataclass(frozen=True)
class Fin:
    """One fin plate: ``base(t)`` and ``outer(t)`` give (n, 3) body coordinates for t (n,)."""

    name: str
    base: EdgeFunction
    outer: EdgeFunction
    quads: tuple[int, int, int, int]  # strip length at detail 0 (fine) .. 3 (coarse)


@dataclass(frozen=True)
class FinArrays:
    """Fin vertices as control-net combinations (V, 8) and triangles (T, 3) into them."""

    index: np.ndarray
    weight: np.ndarray
    weight_d1: np.ndarray
    weight_d2: np.ndarray
    uv: np.ndarray
    triangles: np.ndarray


def carp_fins(net: BodyNet) -> tuple[Fin, ...]:
    """The default fin set, sized from the body: caudal (forked), dorsal, pectoral and pelvic
    pairs, anal. Lengths are fractions of L, heights follow the body's height profile."""
    shape = net.shape
    length = shape.length
    h, w = shape.height, shape.width

    def edge(s, y, z) -> np.ndarray:
        s = np.asarray(s, dtype=np.float64)
        return np.stack(np.broadcast_arrays(s, y, z), axis=-1)

    def caudal_base(t):
        q = 2 * t - 1
        return edge(np.full_like(t, 0.975), q * 0.45 * h(0.975), 0.0)

    def caudal_outer(t):
        q = 2 * t - 1  # -1 lower lobe tip, 0 the fork's notch, 1 upper lobe tip
        # The lobes splay a little to either side, as a carp's do, so the fin is not a flat
        # plate: seen from straight above it still shows (a flat vertical plate would not).
        return edge(1.13 + 0.11 * np.abs(q) ** 1.3, q * 0.16 * length, q * CAUDAL_SPLAY * length)

    def dorsal_base(t):
        s = 0.36 + 0.24 * t
        return edge(s, 0.38 * h(s), 0.0)

    def dorsal_outer(t):
        s = 0.36 + 0.24 * t
        return edge(s + 0.05, 0.5 * h(s) + length * (0.10 - 0.075 * t), 0.0)

    def anal_base(t):
        s = 0.70 + 0.09 * t
        return edge(s, -0.38 * h(s), 0.0)

    def anal_outer(t):
        s = 0.70 + 0.09 * t
        return edge(s + 0.04, -0.5 * h(s) - length * (0.075 - 0.05 * t), 0.0)

    def paired(s0, span, sweep, base_yz, outer_yz, side):
        def base(t):
            s = s0 + span * t
            y, z = base_yz(s)
            return edge(s, y, side * z)

        def outer(t):
            s = s0 + span * t
            y, z = outer_yz(s)
            return edge(s + sweep, y, side * z)

        return base, outer

    fins = [
        Fin("caudal", caudal_base, caudal_outer, (8, 4, 2, 2)),
        Fin("dorsal", dorsal_base, dorsal_outer, (4, 1, 1, 1)),
        Fin("anal", anal_base, anal_outer, (2, 1, 1, 1)),
    ]
    for side, name in ((1.0, "left"), (-1.0, "right")):
        fins.append(
            Fin(
                f"pectoral_{name}",
                *paired(
                    0.30,
                    0.04,
                    0.10,
                    lambda s: (-0.22 * h(s), 0.38 * w(s)),
                    lambda s: (-0.36 * h(s) - 0.02 * length, 0.5 * w(s) + 0.05 * length),
                    side,
                ),
                (2, 1, 1, 1),
            )
        )
        fins.append(
            Fin(
                f"pelvic_{name}",
                *paired(
                    0.50,
                    0.04,
                    0.07,
                    lambda s: (-0.40 * h(s), 0.22 * w(s)),
                    lambda s: (-0.5 * h(s) - 0.035 * length, 0.3 * w(s) + 0.02 * length),
                    side,
                ),
                (2, 1, 1, 1),
            )
        )
    return tuple(fins)


def frame_coefficients(
    net: BodyNet, points: np.ndarray, directions: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Control-net combination of body-coordinate points (N, 3) = (s, y, z).

    Returns ``index`` (N, 8) into the flattened net and ``weight`` (N, 8): the point is
    ``Σ weight · P[index]``. With ``directions`` (N, 3) the weights are instead those of the
    derivative of that map along each direction (a tangent vector; weights sum to 0).
    """
    rings = np.flatnonzero((net.half_width > 0) & (net.half_height > 0))
    stations = net.stations[rings]
    s, y, z = points.T
    pick = np.clip(np.searchsorted(stations, s, side="right") - 1, 0, len(rings) - 2)
    lo, hi = rings[pick], rings[pick + 1]
    spacing = stations[pick + 1] - stations[pick]
    f = (s - stations[pick]) / spacing
    if directions is None:
        g_lo, g_hi = 1.0 - f, f
        dg_lo = dg_hi = np.zeros_like(f)
        dy = dz = np.zeros_like(f)
    else:
        ds, dy, dz = directions.T
        g_lo, g_hi = 1.0 - f, f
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


def fin_arrays(net: BodyNet, fins: tuple[Fin, ...], detail: int) -> FinArrays:
    """Tessellate ``fins`` at ``detail`` (0 fine .. 3 coarse) into double-sided triangles."""
    parts = []
    offset = 0
    for fin in fins:
        quads = fin.quads[min(detail, len(fin.quads) - 1)]
        t = np.linspace(0.0, 1.0, quads + 1)
        base, outer = fin.base(t), fin.outer(t)
        # Tangent along the strip by central differences of the edge functions (they are
        # smooth), the other from base to outer.
        eps = 1e-4
        along_base = (fin.base(t + eps) - fin.base(t - eps)) / (2 * eps)
        along_outer = (fin.outer(t + eps) - fin.outer(t - eps)) / (2 * eps)
        points = np.concatenate([base, outer])  # row 0 = base, row 1 = outer
        along = np.concatenate([along_base, along_outer])
        across = np.concatenate([outer - base, outer - base])
        uv = np.stack([np.tile(t, 2), np.repeat([0.0, 1.0], quads + 1)], axis=-1)
        index, weight = frame_coefficients(net, points)
        _, w_along = frame_coefficients(net, points, along)
        _, w_across = frame_coefficients(net, points, across)
        n = quads + 1
        i = np.arange(quads)
        front = np.concatenate(
            [np.stack([i, i + 1, i + n], -1), np.stack([i + 1, i + 1 + n, i + n], -1)]
        )
        # Side one: tangents (along, across); side two: reversed winding, tangents swapped.
        parts.append((index, weight, w_along, w_across, uv, front + offset))
        parts.append((index, weight, w_across, w_along, uv, front[:, ::-1] + offset + 2 * n))
        offset += 4 * n
    index = np.concatenate([p[0] for p in parts])
    return FinArrays(
        index=index,
        weight=np.concatenate([p[1] for p in parts]),
        weight_d1=np.concatenate([p[2] for p in parts]),
        weight_d2=np.concatenate([p[3] for p in parts]),
        uv=np.concatenate([p[4] for p in parts]),
        triangles=np.concatenate([p[5] for p in parts]),
    )

"""The GPU vertex data of one fish level: factored body vertices and single-sided fins, both
over the fish's ring frames.

The GPU gets a fish's ring frames (:meth:`aquarium.body.net.BodyNet.world_frames`: per ring
its centre, scaled left and scaled up, 3 rows) instead of its 8 R control points: ring point
``j`` is ``pattern[j] @ frame``, so every sum over control points is a sum over frame rows
with the pattern folded into the constant weights. Bodies use
:class:`aquarium.body.mesh.SeparableBody`: per vertex the first of its 4 rings, the factors
along u and, around v, the combination of the ring's 3 frame rows (for the position and for
S_v); the vertex shader fetches 12 rows and reuses them for the position and both tangents.
Fins keep the generic form, 6 terms over frame rows (two rings). The body module emits every
fin triangle twice, once per side; here each fin plate is kept once and drawn without
back-face culling, its normal flipped for the far side: half the fin vertices and triangles.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aquarium.body import FishMesh
from aquarium.body.mesh import PART_BODY, PART_FIN
from aquarium.body.net import RING, BodyNet

FRAME_ROWS = 3  # centre, scaled left, scaled up
FIN_TERMS = 6  # non-zero frame-row terms of a fin vertex (two rings of 3 rows)
BODY_FORMAT = "1i 4f 4f 4f 3f 3f 2f"  # attributes.BODY_VERTEX
FIN_FORMAT = "3i 3i " + " ".join(["3f"] * 6) + " 2f"  # attributes.FIN_VERTEX


@dataclass(frozen=True)
class LevelGeometry:
    """Vertex rows and triangles of one level. ``body_rows`` (Vb, 21) and ``fin_rows``
    (Vf, 26) float32 (ints as their bit patterns) in the order of ``BODY_FORMAT`` and
    ``FIN_FORMAT``; ``body_triangles`` (Tb, 3) and ``fin_triangles`` (Tf, 3) uint32 index
    their own rows."""

    body_rows: np.ndarray
    body_triangles: np.ndarray
    fin_rows: np.ndarray
    fin_triangles: np.ndarray


def level_geometry(mesh: FishMesh, net: BodyNet) -> LevelGeometry:
    """Split ``mesh`` (built on ``net``) into factored body rows and single-sided fin rows,
    both over ring-frame rows."""
    sep = mesh.separable
    if sep is None:
        raise ValueError("the mesh has no separable body description")
    vb = sep.n_vertices
    if not np.all(mesh.part[:vb] == PART_BODY) or not np.all(mesh.part[vb:] == PART_FIN):
        raise ValueError("the mesh's body vertices must come first, then the fins")
    pattern = net.frame_pattern
    ring_points = pattern[(sep.point[:, None] + np.arange(sep.around.shape[1])) % RING]
    around = np.einsum("vk,vkc->vc", sep.around, ring_points)
    around_dv = np.einsum("vk,vkc->vc", sep.around_dv, ring_points)
    body_rows = np.hstack([
        sep.ring[:, None].astype(np.int32).view(np.float32),
        sep.along, sep.along_du, sep.along_dv, around, around_dv, mesh.uv[:vb],
    ]).astype(np.float32)
    on_body = np.all(mesh.triangles < vb, axis=1)
    on_fins = np.all(mesh.triangles >= vb, axis=1)
    if not np.all(on_body | on_fins):
        raise ValueError("a triangle joins body and fin vertices")
    fin_vertices, fin_triangles = single_sided(mesh, mesh.triangles[on_fins] - vb, vb)
    rows, weights = fin_frame_terms(mesh, fin_vertices, pattern)
    # Terms 0-2 go to the first attribute of each pair, 3-5 to the second (FIN_FORMAT).
    fin_rows = np.hstack([
        rows.astype(np.int32).view(np.float32), *weights, mesh.uv[fin_vertices],
    ]).astype(np.float32)
    return LevelGeometry(
        body_rows=np.ascontiguousarray(body_rows),
        body_triangles=np.ascontiguousarray(mesh.triangles[on_body], dtype=np.uint32),
        fin_rows=np.ascontiguousarray(fin_rows),
        fin_triangles=np.ascontiguousarray(fin_triangles, dtype=np.uint32),
    )


def fin_frame_terms(
    mesh: FishMesh, vertices: np.ndarray, pattern: np.ndarray
) -> tuple[np.ndarray, tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """The fin ``vertices`` (Vf,) of ``mesh`` over frame rows: ``rows`` (Vf, 6) int, frame
    row ``3 ring + i`` of each term, and the position, S_u and S_v weights (Vf, 6) each.
    Unused terms have row 0 and weight 0. Raises ValueError if a vertex needs more terms."""
    n_rows = FRAME_ROWS * (mesh.n_control // RING)
    index = mesh.indices[vertices].astype(np.int64)  # (Vf, 12) control points
    ring, point = np.divmod(index, RING)
    frame_row = FRAME_ROWS * ring[..., None] + np.arange(FRAME_ROWS)  # (Vf, 12, 3)
    dense = []
    for weights in (mesh.weights, mesh.weights_du, mesh.weights_dv):
        terms = weights[vertices].astype(np.float64)[..., None] * pattern[point]  # (Vf, 12, 3)
        out = np.zeros((len(vertices), n_rows))
        np.add.at(out, (np.arange(len(vertices))[:, None, None], frame_row), terms)
        dense.append(out)
    used = np.any(np.stack(dense) != 0.0, axis=0)  # (Vf, n_rows)
    if used.sum(axis=1).max() > FIN_TERMS:
        raise ValueError(f"fin vertices must depend on at most {FIN_TERMS} frame rows")
    # The used rows of each vertex first (in row order), then unused ones with weight 0.
    order = np.argsort(~used, axis=1, kind="stable")[:, :FIN_TERMS]
    keep = np.take_along_axis(used, order, axis=1)
    rows = np.where(keep, order, 0)
    weights = tuple(np.where(keep, np.take_along_axis(d, order, axis=1), 0.0) for d in dense)
    return rows, weights


def single_sided(
    mesh: FishMesh, triangles: np.ndarray, offset: int
) -> tuple[np.ndarray, np.ndarray]:
    """One side of double-sided fin ``triangles`` (T, 3) (indices relative to ``offset``).

    Two fin vertices are the same point when their control-net terms and uv agree (the second
    side differs only in the order of its tangents). A triangle whose corners are, as a set,
    those of an earlier triangle is the other side of it and is dropped; the first side keeps
    its winding and tangents (its normal faces the side it is wound counter-clockwise from).
    Returns the mesh vertex indices ``vertices`` (Vf,) kept and the triangles (T', 3) into
    them.
    """
    rows = np.arange(offset, mesh.n_vertices)
    key = np.hstack([
        mesh.indices[rows].astype(np.float64), mesh.weights[rows].astype(np.float64),
        mesh.uv[rows].astype(np.float64),
    ])
    _, first, same = np.unique(key, axis=0, return_index=True, return_inverse=True)
    canonical = first[same.ravel()]  # each fin vertex -> the first vertex at its point
    corners = canonical[triangles]
    _, keep = np.unique(np.sort(corners, axis=1), axis=0, return_index=True)
    kept = corners[np.sort(keep)]
    vertices, compact = np.unique(kept, return_inverse=True)
    return rows[vertices], compact.reshape(kept.shape)

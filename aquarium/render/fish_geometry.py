"""The GPU vertex data of one fish level: factored body vertices and single-sided fins.

Bodies use :class:`aquarium.body.mesh.SeparableBody`: 2 ints and 18 floats a vertex instead
of 12 indices and 36 weights, and the vertex shader reuses the 12 fetched control points for
the position and both tangents. Fins keep the generic form, with the 8 terms a fin vertex has
(:mod:`aquarium.body.fins`). The body module emits every fin triangle twice, once per side;
here each fin plate is kept once and drawn without back-face culling, its normal flipped for
the far side in the fragment shader: half the fin vertices and triangles to process.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aquarium.body import FishMesh
from aquarium.body.mesh import PART_BODY, PART_FIN

FIN_TERMS = 8  # non-zero terms of a fin vertex (two ring frames of 4 points)
BODY_FORMAT = "2i 4f 4f 4f 3f 3f 2f"  # attributes.BODY_VERTEX
FIN_FORMAT = "4i 4i " + " ".join(["4f"] * 6) + " 2f"  # attributes.FIN_VERTEX


@dataclass(frozen=True)
class LevelGeometry:
    """Vertex rows and triangles of one level. ``body_rows`` (Vb, 22) and ``fin_rows``
    (Vf, 34) float32 (ints as their bit patterns) in the order of ``BODY_FORMAT`` and
    ``FIN_FORMAT``; ``body_triangles`` (Tb, 3) and ``fin_triangles`` (Tf, 3) uint32 index
    their own rows."""

    body_rows: np.ndarray
    body_triangles: np.ndarray
    fin_rows: np.ndarray
    fin_triangles: np.ndarray


def level_geometry(mesh: FishMesh) -> LevelGeometry:
    """Split ``mesh`` into factored body rows and single-sided fin rows."""
    sep = mesh.separable
    if sep is None:
        raise ValueError("the mesh has no separable body description")
    vb = sep.n_vertices
    if not np.all(mesh.part[:vb] == PART_BODY) or not np.all(mesh.part[vb:] == PART_FIN):
        raise ValueError("the mesh's body vertices must come first, then the fins")
    body_rows = np.hstack([
        np.stack([sep.ring, sep.point], axis=1).astype(np.int32).view(np.float32),
        sep.along, sep.along_du, sep.along_dv, sep.around, sep.around_dv, mesh.uv[:vb],
    ]).astype(np.float32)
    on_body = np.all(mesh.triangles < vb, axis=1)
    on_fins = np.all(mesh.triangles >= vb, axis=1)
    if not np.all(on_body | on_fins):
        raise ValueError("a triangle joins body and fin vertices")
    fin_vertices, fin_triangles = single_sided(mesh, mesh.triangles[on_fins] - vb, vb)
    if np.any(np.abs(mesh.weights[fin_vertices][:, FIN_TERMS:]) > 0) or np.any(
        np.abs(mesh.weights_du[fin_vertices][:, FIN_TERMS:]) > 0
    ):
        raise ValueError(f"fin vertices must have at most {FIN_TERMS} terms")
    terms = slice(0, FIN_TERMS)
    fin_rows = np.hstack([
        mesh.indices[fin_vertices][:, terms].astype(np.int32).view(np.float32),
        mesh.weights[fin_vertices][:, terms],
        mesh.weights_du[fin_vertices][:, terms],
        mesh.weights_dv[fin_vertices][:, terms],
        mesh.uv[fin_vertices],
    ]).astype(np.float32)
    return LevelGeometry(
        body_rows=np.ascontiguousarray(body_rows),
        body_triangles=np.ascontiguousarray(mesh.triangles[on_body], dtype=np.uint32),
        fin_rows=np.ascontiguousarray(fin_rows),
        fin_triangles=np.ascontiguousarray(fin_triangles, dtype=np.uint32),
    )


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

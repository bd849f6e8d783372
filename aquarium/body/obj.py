"""Wavefront OBJ export of an evaluated fish mesh (positions, uv, normals, triangles)."""

from __future__ import annotations

import os

import numpy as np

from aquarium.fileio import atomic_text


def write_obj(
    path: str | os.PathLike,
    positions: np.ndarray,
    normals: np.ndarray,
    uv: np.ndarray,
    triangles: np.ndarray,
    comment: str = "",
) -> None:
    """Write one mesh to ``path`` atomically.

    ``positions`` (V, 3) and ``normals`` (V, 3) metres / unit vectors, ``uv`` (V, 2),
    ``triangles`` (T, 3) zero-based, counter-clockwise seen from outside. Every face refers to
    the same vertex, uv and normal index (``f a/a/a b/b/b c/c/c``, one-based).
    """
    positions = np.asarray(positions, dtype=np.float64)
    normals = np.asarray(normals, dtype=np.float64)
    uv = np.asarray(uv, dtype=np.float64)
    faces = np.asarray(triangles, dtype=np.int64) + 1
    lines = [f"# {line}" for line in comment.splitlines()]
    lines.append(f"# {len(positions)} vertices, {len(faces)} triangles")
    lines += [f"v {x:.7g} {y:.7g} {z:.7g}" for x, y, z in positions]
    lines += [f"vt {s:.6g} {t:.6g}" for s, t in uv]
    lines += [f"vn {x:.6f} {y:.6f} {z:.6f}" for x, y, z in normals]
    lines += [f"f {a}/{a}/{a} {b}/{b}/{b} {c}/{c}/{c}" for a, b, c in faces]
    with atomic_text(path, newline="\n") as f:
        f.write("\n".join(lines))
        f.write("\n")

"""Level of detail by projected size, vectorised over fish.

Each mesh level has a typical edge length relative to the body length (measured once on the
straight fish). A fish is drawn with the coarsest level whose edges on screen stay below a
target in pixels, so outlines look smooth at any size while small fish cost few triangles
(on a software rasteriser the cost is mostly per triangle, NOTES-GL.md).
"""

from __future__ import annotations

import numpy as np

from aquarium.body import FishMesh

# 20 px rather than a finer target: on llvmpipe each triangle costs ~0.15 us of set-up, and at
# 20 px a 0.2 m fish seen across the whole tank (~200-260 px) takes 12 x 12 (about half the
# triangles of 18 x 16) with an outline whose facets are hard to see at 1:1.
TARGET_EDGE_PX = 20.0
# The renderer's levels, (along, around) body tessellations finest first (the fins' detail
# follows ``around``, :func:`aquarium.body.model.fin_detail`). With the target above: the
# finest beyond ~390 px of body length (a fish filling a quarter of a 720p screen, ~640 px,
# keeps a smooth outline), 18 x 16 (the body model's silhouette level) from ~265 px, then
# 12 x 12, 8 x 8 from ~175 px and, below ~130 px, 6 x 4 (a 70 px fish is a few pixels thick: a
# diamond section lit per vertex reads as round, and saves a third of its triangles).
# Around is kept a multiple of 4 or 6 so the back, belly and flanks (v = 0, 1/4, 1/2, 3/4) are
# vertices where the outline seen from the side or from above passes.
RENDER_LEVELS = ((30, 32), (18, 16), (12, 12), (8, 8), (6, 4))
# From this level on (fish below ~265 px long) bodies are lit per vertex: per-pixel shading is
# what a software rasteriser pays most for (with 100 fish at 12 x 12 this took the frame from
# ~51 to ~63 fps on llvmpipe); the highlight gets a little softer, the outline is unchanged.
VERTEX_LIT_FROM = 2


def relative_edge_lengths(
    meshes: list[FishMesh], rest_net: np.ndarray, length: float
) -> np.ndarray:
    """(n_levels,) the mean body edge length of each mesh on ``rest_net`` (n_control, 3), as a
    fraction of the body ``length`` (m). Finest first, so the values increase."""
    out = []
    for mesh in meshes:
        positions = mesh.positions(rest_net)
        body = mesh.triangles[np.all(mesh.part[mesh.triangles] == 0, axis=1)]
        corners = positions[body]  # (T, 3, 3)
        edges = np.linalg.norm(corners - np.roll(corners, 1, axis=1), axis=-1)
        out.append(edges.mean() / length)
    return np.asarray(out)


def choose_levels(
    screen_lengths: np.ndarray, relative_edges: np.ndarray, target_px: float = TARGET_EDGE_PX
) -> np.ndarray:
    """(K,) int level per fish: the coarsest level whose edges span at most ``target_px``.

    ``screen_lengths`` (K,) are the fish's projected body lengths in pixels;
    ``relative_edges`` (n_levels,) increasing, from :func:`relative_edge_lengths`. A fish too
    big for every level gets level 0 (the finest).
    """
    edge_px = screen_lengths[:, None] * relative_edges[None, :]  # (K, n_levels)
    fits = edge_px <= target_px
    # The coarsest fitting level is the last True along each row; none fits -> 0.
    coarsest = len(relative_edges) - 1 - np.argmax(fits[:, ::-1], axis=1)
    return np.where(fits.any(axis=1), coarsest, 0)


def bin_by_level(
    levels: np.ndarray, n_levels: int, keys: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """Fish indices grouped by level: ``order`` (M,) int32 fish indices sorted by level and,
    within a level, by ``keys`` (K,) ascending (e.g. the distance from the camera; None keeps
    the fish's own order; ties keep it too), and ``starts`` (n_levels + 1,) such that level l
    draws ``order[starts[l]:starts[l + 1]]``. Fish with level -1 (culled) are left out.
    """
    visible = np.flatnonzero(levels >= 0)
    if keys is None:
        ranking = np.argsort(levels[visible], kind="stable")
    else:
        ranking = np.lexsort((np.asarray(keys)[visible], levels[visible]))
    order = visible[ranking].astype(np.int32)
    counts = np.bincount(levels[visible], minlength=n_levels)
    starts = np.concatenate([[0], np.cumsum(counts)])
    return order, starts

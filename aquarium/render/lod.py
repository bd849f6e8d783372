"""Level of detail by projected size, vectorised over fish.

Each mesh level has an outline error: how far the exact NURBS surface strays from the
level's straight edges, relative to the body length (:func:`aquarium.body.mesh.chord_deviation`,
measured once on a straight and a bent fish). A fish is drawn with the coarsest level whose
error on screen stays within a tolerance in pixels, so outlines look smooth at any size while
small fish cost few triangles (on a software rasteriser the cost is per triangle and per 4 x 4
block a triangle touches, docs/GL-NOTES.md).
"""

from __future__ import annotations

import numpy as np

from aquarium.body import FishMesh
from aquarium.body.mesh import chord_deviation
from aquarium.body.net import BodyNet

# The most an edge may stray from the exact surface, in pixels. 3.5 px keeps a fish a quarter
# of a 720p screen long (~640 px) at the finest level. It is a bound over every edge and view:
# seen from the top or the front the outline strays about half of it (test_body_silhouette).
# (The earlier rule, edges under 20 px, let 12 x 12 fish reach 5.5 px.)
OUTLINE_TOLERANCE_PX = 3.5
# The renderer's levels, (along, around) body tessellations finest first (the fins' detail
# follows ``around``, :func:`aquarium.body.model.fin_detail`). With the tolerance above they
# serve fish of (body length on screen): 30 x 32 beyond ~565 px, 18 x 16 from ~267 px,
# 12 x 12 from ~224 px, 10 x 8 from ~184 px, 8 x 8 from ~76 px, and 6 x 4 below (a fish that
# small is a few pixels thick: a diamond section lit per vertex reads as round).
# Around is kept a multiple of 4 so the back, belly and flanks (v = 0, 1/4, 1/2, 3/4) are
# vertices where the outline seen from the side or from above passes.
RENDER_LEVELS = ((30, 32), (18, 16), (12, 12), (10, 8), (8, 8), (6, 4))
# From this level on (fish below ~267 px long) bodies are lit per vertex: per-pixel shading is
# what a software rasteriser pays most for (with 100 fish at 12 x 12 this took the frame from
# ~51 to ~63 fps on llvmpipe); the highlight gets a little softer, the outline is unchanged.
VERTEX_LIT_FROM = 2
# The poses the outline error is measured on: straight, and every joint bent by 15 degrees.
ERROR_POSES = np.radians([[0.0] * 9, [0.0] * 5 + [15.0] * 4])


def relative_outline_errors(meshes: list[FishMesh], net: BodyNet, control_nets: np.ndarray,
                            length: float) -> np.ndarray:
    """(n_levels,) the outline error of each mesh: the largest :func:`chord_deviation` over
    ``control_nets`` (P, n_control, 3) of a fish ``length`` metres long, as a fraction of it."""
    return np.asarray([
        max(chord_deviation(mesh, net, control_net) for control_net in control_nets) / length
        for mesh in meshes
    ])


def choose_levels(
    screen_lengths: np.ndarray,
    relative_errors: np.ndarray,
    tolerance_px: float = OUTLINE_TOLERANCE_PX,
) -> np.ndarray:
    """(K,) int level per fish: the coarsest level whose outline error is within
    ``tolerance_px``.

    ``screen_lengths`` (K,) are the fish's projected body lengths in pixels;
    ``relative_errors`` (n_levels,) from :func:`relative_outline_errors`. A fish too big for
    every level gets level 0 (the finest).
    """
    error_px = screen_lengths[:, None] * relative_errors[None, :]  # (K, n_levels)
    fits = error_px <= tolerance_px
    # The coarsest fitting level is the last True along each row; none fits -> 0.
    coarsest = len(relative_errors) - 1 - np.argmax(fits[:, ::-1], axis=1)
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

"""The paper's grid search reaches the optimum of V = J + W·K that an exhaustive search finds,
on a case small enough to search exhaustively (a fish of the model's own body outline)."""

from __future__ import annotations

import numpy as np

from aquarium.body.net import BodyNet
from aquarium.body.shape import FishShape
from aquarium.body.silhouette import BodyOutline
from aquarium.extract.evaluation import ViewData, evaluation
from aquarium.extract.foreground import Observation, edge_distance, signed_distance
from aquarium.extract.grid import grid_search, lattice
from aquarium.pose import GX, GZ, RY
from aquarium.views import OrthoView

SHAPE = FishShape(length=0.05)
VIEW = OrthoView("top", (160, 120), (0.0, 0.0), 1000.0)  # 50 pixels of fish
BOX = (0, 0, 160, 120)


def _observation(outline: BodyOutline, pose: np.ndarray) -> Observation:
    mask = outline.masks(pose[None], VIEW, BOX, np.array([SHAPE.length]))[0]
    image = np.where(mask > 0, 60, 200).astype(np.uint8)
    rows, cols = np.nonzero(mask)
    return Observation(BOX, mask, signed_distance(mask), edge_distance(image, mask, 20),
                       int(mask.sum()), np.array([cols.mean(), rows.mean()]) + 0.5)


def test_grid_search_reaches_the_exhaustive_optimum():
    outline = BodyOutline(BodyNet(SHAPE))
    truth = np.array([0.0012, 0.1, -0.0007, np.radians(20.0), 0, 0, 0, 0, 0])
    data = ViewData(VIEW, _observation(outline, truth))
    start = truth.copy()
    start[GX] += 5 / VIEW.pixels_per_metre
    start[GZ] -= 4 / VIEW.pixels_per_metre
    start[RY] -= np.radians(7.0)
    found = grid_search(outline, start, data, None, SHAPE.length)
    # Every pose on the 1 px / 1° lattice within ±8 px and ±12° of the start (the coarse
    # stage spans ±9 px and ±15°), bends held straight.
    px, deg = 1 / VIEW.pixels_per_metre, np.radians(1.0)
    candidates = lattice(start, [(GX, px, 8), (GZ, px, 8), (RY, deg, 12)])
    values = evaluation(outline, candidates, [data], SHAPE.length)
    optimum = candidates[np.argmin(values)]
    assert evaluation(outline, found[None], [data], SHAPE.length)[0] <= values.min()
    np.testing.assert_allclose(found[[GX, GZ]], optimum[[GX, GZ]], atol=px * 1.01)
    assert abs(found[RY] - optimum[RY]) <= deg * 1.01
    # and the optimum is the truth: V is zero there (no pixel and no edge differs)
    np.testing.assert_allclose(optimum[[GX, GZ, RY]], truth[[GX, GZ, RY]], atol=1e-9)

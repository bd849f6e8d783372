"""``--method grid``: the paper's literal coarse-to-fine search (3.3.3), kept as the baseline.

Top view first: Gx, Gz and Ry on a coarse lattice (3 px, 3°) around the prediction, then a fine
one (1 px, 1°) around the best; then A0..A3 one at a time; then, in the side view, Gy and Rz.
Every candidate is scored by V = J + W·K (:func:`aquarium.extract.evaluation.evaluation`); all
candidates of a stage are evaluated as one batch.
"""

from __future__ import annotations

import itertools

import numpy as np

from aquarium.body.silhouette import BodyOutline
from aquarium.extract.evaluation import ViewData, evaluation
from aquarium.pose import A0, GX, GY, GZ, RY, RZ

COARSE_PX, COARSE_DEG, COARSE_STEPS = 3.0, 3.0, 3  # ±3 steps of 3 px, ±5 steps of 3°
COARSE_ANGLE_STEPS = 5
FINE_PX, FINE_DEG, FINE_STEPS = 1.0, 1.0, 2
BEND_DEG, BEND_STEPS = 3.0, 5  # each bend: ±15° in 3° steps, then ±2° in 1° steps


def lattice(centre: np.ndarray, axes: list[tuple[int, float, int]]) -> np.ndarray:
    """Candidates (K, 9): ``centre`` (9,) with each (parameter, step, steps) of ``axes``
    varied over ``-steps..steps`` times ``step``, every combination."""
    offsets = [np.arange(-n, n + 1) * step for _, step, n in axes]
    combos = np.array(list(itertools.product(*offsets)))
    poses = np.tile(centre, (len(combos), 1))
    for column, (param, _, _) in enumerate(axes):
        poses[:, param] += combos[:, column]
    return poses


def best(outline: BodyOutline, poses: np.ndarray, views: list[ViewData], length: float):
    """The candidate (9,) of ``poses`` (K, 9) with the lowest V, and that V."""
    values = evaluation(outline, poses, views, length)
    i = int(np.argmin(values))
    return poses[i], float(values[i])


def grid_search(
    outline: BodyOutline,
    start: np.ndarray,
    top: ViewData,
    side: ViewData | None,
    length: float,
) -> np.ndarray:
    """The pose (9,) radians found by the coarse-to-fine search from ``start`` (9,)."""
    ppm = top.view.pixels_per_metre
    deg = np.pi / 180
    pose = np.asarray(start, dtype=np.float64)
    for px, angle, steps, angle_steps in (
        (COARSE_PX, COARSE_DEG, COARSE_STEPS, COARSE_ANGLE_STEPS),
        (FINE_PX, FINE_DEG, FINE_STEPS, FINE_STEPS),
    ):
        axes = [(GX, px / ppm, steps), (GZ, px / ppm, steps), (RY, angle * deg, angle_steps)]
        pose, _ = best(outline, lattice(pose, axes), [top], length)
    for bend in range(A0, A0 + 4):
        for step, steps in ((BEND_DEG, BEND_STEPS), (FINE_DEG, FINE_STEPS)):
            pose, _ = best(outline, lattice(pose, [(bend, step * deg, steps)]), [top], length)
    if side is not None:
        side_ppm = side.view.pixels_per_metre
        for px, angle, steps, angle_steps in (
            (COARSE_PX, COARSE_DEG, COARSE_STEPS, COARSE_ANGLE_STEPS),
            (FINE_PX, FINE_DEG, FINE_STEPS, FINE_STEPS),
        ):
            axes = [(GY, px / side_ppm, steps), (RZ, angle * deg, angle_steps)]
            pose, _ = best(outline, lattice(pose, axes), [side], length)
    return pose

"""Where the procedural swimmer's fish start: spread over the tank, apart, facing open water.

A school that starts bunched in the middle, all facing the same way and beating in step, looks
like a spawn point, not a tank of fish. Positions here are stratified: the box is cut into a
grid of at least K near-cubic cells, K of the cells are drawn, and each fish sits in the middle
part of its own cell, so that no two fish are closer than :data:`JITTER`'s share of a cell
apart while the pattern is random, not a lattice.
"""

from __future__ import annotations

import numpy as np

from aquarium.swimmer.swim_steering import wall_ahead

JITTER = 0.6
"""Each fish lies in the middle ``JITTER`` of its cell along every axis: fish are at least
``(1 - JITTER)`` of the smallest cell side apart."""

HEADING_DRAWS = 8
"""Fresh headings drawn for a fish whose way ahead is not free before it is pointed along the
tank's long axis."""


def grid_counts(size: np.ndarray, n: int) -> np.ndarray:
    """Cells (3,) int along each axis of a box ``size`` (3,) m: at least ``n`` cells in all,
    each as near a cube as the counts allow (the longest cell side is split next)."""
    counts = np.ones(3, dtype=np.int64)
    while int(np.prod(counts)) < n:
        counts[np.argmax(size / counts)] += 1
    return counts


def spread_positions(
    rng: np.random.Generator, lower: np.ndarray, upper: np.ndarray, n: int
) -> np.ndarray:
    """``n`` points (n, 3) m in the box ``lower``..``upper`` (3,) m, one per drawn grid cell.

    The cells are drawn without replacement, so points are at least ``(1 - JITTER)`` times the
    smallest cell side apart (:func:`grid_counts` keeps cells near cubic).
    """
    size = upper - lower
    counts = grid_counts(size, n)
    cells = rng.choice(int(np.prod(counts)), size=n, replace=False)
    index = np.stack(np.unravel_index(cells, tuple(counts)), axis=-1)  # (n, 3)
    offset = 0.5 + JITTER * (rng.random((n, 3)) - 0.5)
    return lower + (index + offset) * (size / counts)


def open_headings(
    rng: np.random.Generator,
    position: np.ndarray,
    reach: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
) -> np.ndarray:
    """Headings (K,) radians drawn at random, each with ``reach`` (K,) m of way free ahead.

    ``position`` (K, 3) m; ``lower``, ``upper`` (K, 3) m, the box each fish steers to stay in.
    A fish none of whose :data:`HEADING_DRAWS` draws is free faces along the box's longer
    horizontal axis, towards the farther wall.
    """
    k = len(position)
    psi = rng.uniform(-np.pi, np.pi, k)
    for _ in range(HEADING_DRAWS):
        blocked = wall_ahead(position, np.cos(psi), np.sin(psi), reach, lower, upper)
        if not blocked.any():
            return psi
        psi = np.where(blocked, rng.uniform(-np.pi, np.pi, k), psi)
    blocked = wall_ahead(position, np.cos(psi), np.sin(psi), reach, lower, upper)
    middle = 0.5 * (lower + upper)
    along_x = (upper[:, 0] - lower[:, 0]) >= (upper[:, 2] - lower[:, 2])
    # Heading 0 faces +x, pi/2 faces -z (DESIGN.md): face away from the nearer end.
    towards_x = np.where(position[:, 0] <= middle[:, 0], 0.0, np.pi)
    towards_z = np.where(position[:, 2] >= middle[:, 2], np.pi / 2, -np.pi / 2)
    fallback = np.where(along_x, towards_x, towards_z)
    return np.where(blocked, fallback, psi)

"""The spatial grid over the tank that finds a crowd's neighbours, compiled (numba).

Cells are cubes of ``size`` m from the tank's lower corner, ``dims`` (3,) of them along x, y, z;
a fish's cell is its G's, clamped into the grid. :func:`grid_cells` sorts the fish by cell
(stably: by index within a cell); :func:`grid_neighbours` walks the 27 cells around each
asking fish, nearest offsets first, and takes the first members it meets. Each is one pass
over its fish, where numpy needed a sort of all keys and a dozen (n, 27, M) arrays.
"""

from __future__ import annotations

import numpy as np
from numba import float64, int64, njit

from aquarium.motion.capsule_geometry import F1, I1

# G of the fish (K, 3) m, any layout: the scheduler's poses' first three columns.
_POSITIONS = float64[:, :]

# The 27 cell offsets, nearest first (by the sum of |offsets|, then in order): a fish's own
# cell, then the six that share a face, the twelve that share an edge, the eight corners.
CELL_OFFSETS = np.array(
    sorted(((a, b, c) for a in (-1, 0, 1) for b in (-1, 0, 1) for c in (-1, 0, 1)),
           key=lambda o: (abs(o[0]) + abs(o[1]) + abs(o[2]), o)),
    dtype=np.int64,
)


@njit(cache=True, inline="always")
def _cell(positions, f, lower, size, dims, axis):
    """Fish f's cell index along ``axis``: its G's, truncated (as ``astype(int64)``), clamped."""
    c = int((positions[f, axis] - lower[axis]) / size)
    return min(max(c, 0), dims[axis] - 1)


@njit((_POSITIONS, F1, float64, I1), cache=True)
def grid_cells(positions, lower, size, dims):
    """The fish (K,) sorted by cell (stably) and each cell's first place in that order
    (C + 1,), C = dims' product: cell c holds ``order[start[c]:start[c + 1]]``. ``positions``
    (K, 3) m, the grid's ``lower`` corner (3,) m."""
    k = len(positions)
    n_cells = dims[0] * dims[1] * dims[2]
    key = np.empty(k, dtype=np.int64)
    start = np.zeros(n_cells + 1, dtype=np.int64)
    for f in range(k):
        x = _cell(positions, f, lower, size, dims, 0)
        y = _cell(positions, f, lower, size, dims, 1)
        z = _cell(positions, f, lower, size, dims, 2)
        key[f] = (x * dims[1] + y) * dims[2] + z
        start[key[f] + 1] += 1
    for c in range(n_cells):
        start[c + 1] += start[c]
    order = np.empty(k, dtype=np.int64)
    filled = start[:-1].copy()
    for f in range(k):
        order[filled[key[f]]] = f
        filled[key[f]] += 1
    return order, start


@njit((I1, _POSITIONS, F1, float64, I1, I1, I1, int64), cache=True)
def grid_neighbours(fish, positions, lower, size, dims, order, start, most):
    """(n, most) int64: for each of ``fish`` (n,), the first ``most`` other fish met in its 27
    cells (nearest offsets first, each cell in ``order``) among the first ``most + 1`` members
    met, -1 padding; the grid of :func:`grid_cells`."""
    n = len(fish)
    out = np.full((n, most), -1, dtype=np.int64)
    for i in range(n):
        f = fish[i]
        cx = _cell(positions, f, lower, size, dims, 0)
        cy = _cell(positions, f, lower, size, dims, 1)
        cz = _cell(positions, f, lower, size, dims, 2)
        met = got = 0
        for o in range(len(CELL_OFFSETS)):
            x, y, z = cx + CELL_OFFSETS[o, 0], cy + CELL_OFFSETS[o, 1], cz + CELL_OFFSETS[o, 2]
            if not (0 <= x < dims[0] and 0 <= y < dims[1] and 0 <= z < dims[2]):
                continue
            key = (x * dims[1] + y) * dims[2] + z
            for place in range(start[key], start[key + 1]):
                if met > most:
                    break
                met += 1
                member = order[place]
                if member != f and got < most:
                    out[i, got] = member
                    got += 1
            if met > most:
                break
    return out

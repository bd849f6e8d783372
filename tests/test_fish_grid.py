"""The crowd's spatial grid against a plain Python walk of the same cells."""

from __future__ import annotations

import numpy as np

from aquarium.motion.fish_grid import CELL_OFFSETS, grid_cells, grid_neighbours


def cells_of(positions, lower, size, dims):
    return np.clip(((positions - lower) / size).astype(np.int64), 0, dims - 1)


def test_grid_sorts_fish_by_cell_stably_and_counts_each_cell(rng):
    lower, size, dims = np.array([-0.5, 0.0, -0.3]), 0.12, np.array([9, 4, 6])
    # Some fish outside the grid too: they are clamped into its edge cells.
    positions = rng.uniform(lower - 0.1, lower + size * dims + 0.1, (500, 3))
    order, start = grid_cells(positions, lower, size, dims)
    cell = cells_of(positions, lower, size, dims)
    key = (cell[:, 0] * dims[1] + cell[:, 1]) * dims[2] + cell[:, 2]
    np.testing.assert_array_equal(order, np.argsort(key, kind="stable"))
    np.testing.assert_array_equal(np.diff(start), np.bincount(key, minlength=dims.prod()))


def test_neighbours_are_the_first_met_in_the_nearest_cells(rng):
    lower, size, dims = np.zeros(3), 0.1, np.array([6, 3, 4])
    positions = rng.uniform(0, size * dims, (300, 3))
    order, start = grid_cells(positions, lower, size, dims)
    cell = cells_of(positions, lower, size, dims)
    fish = rng.choice(300, 40, replace=False)
    for most in (0, 1, 4, 12):
        got = grid_neighbours(fish, positions, lower, size, dims, order, start, most)
        assert got.shape == (40, most)
        for row, f in zip(got, fish, strict=True):
            met = []
            for offset in CELL_OFFSETS:
                c = cell[f] + offset
                if np.all((c >= 0) & (c < dims)):
                    inside = np.flatnonzero(np.all(cell == c, axis=1))  # in index order
                    met.extend(inside.tolist())
            want = [m for m in met[: most + 1] if m != f][:most]
            np.testing.assert_array_equal(row, want + [-1] * (most - len(want)))

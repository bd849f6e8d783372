"""The recent past of every fish: a preallocated ring of poses for the panel's plots and the
selected fish's trail.

One (capacity, K, 9) float64 array written in place each simulated frame: no lists, no
allocation per frame. Adding or removing fish keeps the rows of the fish that stay.
"""

from __future__ import annotations

import numpy as np


class PoseHistory:
    """The last ``capacity`` frames of poses (K, 9) radians."""

    def __init__(self, capacity: int, n_fish: int):
        self.capacity = int(capacity)
        self._poses = np.full((self.capacity, n_fish, 9), np.nan)
        self._count = 0  # frames written so far
        self._head = 0  # the row the next frame goes to

    @property
    def n_fish(self) -> int:
        return self._poses.shape[1]

    def __len__(self) -> int:
        return min(self._count, self.capacity)

    def append(self, poses: np.ndarray) -> None:
        """Record one frame of poses (K, 9)."""
        self._poses[self._head] = poses
        self._head = (self._head + 1) % self.capacity
        self._count += 1

    def fish(self, index: int) -> np.ndarray:
        """(n, 9) the recorded frames of fish ``index``, oldest first (a copy); rows from
        before the fish existed are NaN."""
        n = len(self)
        rows = (self._head - n + np.arange(n)) % self.capacity
        return self._poses[rows, index]

    def add_fish(self, count: int) -> None:
        """Room for ``count`` more fish at the end, with no past."""
        pad = np.full((self.capacity, count, 9), np.nan)
        self._poses = np.concatenate([self._poses, pad], axis=1)

    def remove_fish(self, indices: np.ndarray) -> None:
        """Forget fish ``indices``; the others keep their order (as the scheduler does)."""
        self._poses = np.delete(self._poses, np.asarray(indices, dtype=np.int64), axis=1)

"""Per-fish control-point queues (paper 5.1): each fish visits its own points in order.

A fish with a non-empty queue seeks the first point (its *target*); when its G comes within
``arrive_radius`` of it at any frame, the point is dropped and the next one becomes the target.
A fish whose queue is empty swims freely (its target row is NaN).
"""

from __future__ import annotations

import numpy as np

ARRIVE_RADIUS_M = 0.05


class ControlQueues:
    """The queues of K fish.

    Attributes
    ----------
    pending : K lists of (3,) float64 points (m), the current target first.
    targets : (K, 3) float64, each fish's current target, NaN rows for free fish.
    visited : (K,) int64, points each fish has reached since it was created.
    since : (K,) int64, the frame at which each fish's current target became current.
    arrive_radius : m.
    """

    def __init__(self, n_fish: int, arrive_radius: float = ARRIVE_RADIUS_M):
        self.pending: list[list[np.ndarray]] = [[] for _ in range(n_fish)]
        self.targets = np.full((n_fish, 3), np.nan)
        self.visited = np.zeros(n_fish, dtype=np.int64)
        self.since = np.zeros(n_fish, dtype=np.int64)
        self.arrive_radius = float(arrive_radius)

    @property
    def seeking(self) -> np.ndarray:
        """(K,) bool: the fish that have a target."""
        return ~np.isnan(self.targets[:, 0])

    def push(self, fish: int, point: np.ndarray, frame: int) -> None:
        """Append ``point`` (3,) m to the queue of ``fish``."""
        queue = self.pending[fish]
        queue.append(np.array(point, dtype=np.float64))
        if len(queue) == 1:
            self.targets[fish] = queue[0]
            self.since[fish] = frame

    def pop_last(self, fish: int, frame: int) -> None:
        """Drop the last queued point of ``fish`` (nothing when its queue is empty)."""
        queue = self.pending[fish]
        if queue:
            queue.pop()
            self._retarget(fish, frame, changed=not queue)

    def clear(self, fish: int) -> None:
        self.pending[fish].clear()
        self.targets[fish] = np.nan

    def points(self, fish: int) -> np.ndarray:
        """(m, 3) float64 the pending points of ``fish``, the current target first."""
        queue = self.pending[fish]
        return np.array(queue).reshape(len(queue), 3)

    def arrive(self, positions: np.ndarray, frame: int) -> None:
        """Advance the queue of every fish whose G ``positions`` (K, 3) is within the radius of
        its target."""
        seeking = np.flatnonzero(self.seeking)
        if not len(seeking):
            return
        d = np.linalg.norm(positions[seeking] - self.targets[seeking], axis=1)
        for fish in seeking[d <= self.arrive_radius]:
            self.pending[fish].pop(0)
            self.visited[fish] += 1
            self._retarget(int(fish), frame, changed=True)

    def _retarget(self, fish: int, frame: int, changed: bool) -> None:
        queue = self.pending[fish]
        self.targets[fish] = queue[0] if queue else np.nan
        if changed:
            self.since[fish] = frame

    def append(self, count: int, frame: int) -> None:
        """Room for ``count`` more fish, free."""
        self.pending.extend([] for _ in range(count))
        self.targets = np.concatenate([self.targets, np.full((count, 3), np.nan)])
        self.visited = np.concatenate([self.visited, np.zeros(count, dtype=np.int64)])
        self.since = np.concatenate([self.since, np.full(count, frame, dtype=np.int64)])

    def keep(self, keep: np.ndarray) -> None:
        """Keep only the fish where ``keep`` (K,) bool, in their order."""
        self.pending = [q for q, k in zip(self.pending, keep, strict=True) if k]
        self.targets, self.visited, self.since = (
            self.targets[keep], self.visited[keep], self.since[keep]
        )

"""The tank: a box of water, origin at the centre of the floor, y up (DESIGN.md)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Tank:
    """Inner size of the tank in metres: ``width`` along x, ``height`` along y, ``depth`` along z.

    It spans x in [-width/2, width/2], y in [0, height], z in [-depth/2, depth/2].
    """

    width: float = 0.90
    height: float = 0.45
    depth: float = 0.45

    @property
    def size(self) -> np.ndarray:
        """(3,) float64: width, height, depth (m)."""
        return np.array([self.width, self.height, self.depth])

    @property
    def lower(self) -> np.ndarray:
        """(3,) float64: the corner with the smallest x, y, z (m)."""
        return np.array([-self.width / 2, 0.0, -self.depth / 2])

    @property
    def upper(self) -> np.ndarray:
        """(3,) float64: the corner with the largest x, y, z (m)."""
        return np.array([self.width / 2, self.height, self.depth / 2])

    @property
    def centre(self) -> np.ndarray:
        """(3,) float64: the middle of the water volume (m)."""
        return (self.lower + self.upper) / 2

    def contains(self, points: np.ndarray, margin: float = 0.0) -> np.ndarray:
        """Whether points (..., 3) lie inside the tank shrunk by ``margin`` metres: (...,) bool."""
        points = np.asarray(points)
        return np.all((points >= self.lower + margin) & (points <= self.upper - margin), axis=-1)


DEFAULT_TANK = Tank()

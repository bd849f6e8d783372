"""Orthographic image mappings for the top and front views (DESIGN.md).

One definition serves the body model's CPU silhouettes (the extractor matches them against
video) and the renderer's orthographic cameras, so a pixel means the same place in both.

- ``top``: looks along -y; image x grows with world x, image y grows with world z
  (so -z is up in the image).
- ``front``: looks along -z (from the +z glass); image x grows with world x, image y grows with
  -y (so +y is up in the image).
- ``mirror``: either view filmed through a mirror: image x grows with -x instead.

Pixel ``(col, row)`` covers ``[col, col+1) x [row, row+1)``; its centre is at ``+0.5``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from aquarium.tank import Tank

ViewName = Literal["top", "front"]


@dataclass(frozen=True)
class OrthoView:
    """An orthographic view: ``size`` (width, height) pixels, centred on ``centre`` (2,) metres
    in the view plane (x, z) for top and (x, y) for front, at ``pixels_per_metre``; with
    ``mirror`` the columns grow with -x (a view seen through a mirror)."""

    name: ViewName
    size: tuple[int, int]
    centre: tuple[float, float]
    pixels_per_metre: float
    mirror: bool = False

    def project(self, points: np.ndarray) -> np.ndarray:
        """World points (..., 3) metres -> image coordinates (..., 2) pixels (col, row)."""
        matrix, offset = self.affine
        return np.asarray(points, dtype=np.float64) @ matrix.T + offset

    @property
    def affine(self) -> tuple[np.ndarray, np.ndarray]:
        """``(matrix (2, 3), offset (2,))``: pixel = matrix @ world point + offset; a world
        vector (a difference of points) maps by ``matrix`` alone."""
        w, h = self.size
        cx, cy = self.centre
        ppm = self.pixels_per_metre
        sign = -1.0 if self.mirror else 1.0
        matrix = np.zeros((2, 3))
        matrix[0, 0] = sign * ppm
        if self.name == "top":
            matrix[1, 2] = ppm
            offset = np.array([w / 2 - sign * cx * ppm, h / 2 - cy * ppm])
        else:
            matrix[1, 1] = -ppm
            offset = np.array([w / 2 - sign * cx * ppm, h / 2 + cy * ppm])
        return matrix, offset

    @property
    def half_extent(self) -> tuple[float, float]:
        """Half the visible width and height in metres."""
        w, h = self.size
        return w / 2 / self.pixels_per_metre, h / 2 / self.pixels_per_metre

    @classmethod
    def fit_tank(cls, name: ViewName, size: tuple[int, int], tank: Tank, margin: float = 1.05):
        """The view of ``name`` that shows the whole tank, centred, with a small margin."""
        w, h = size
        if name == "top":
            extent, centre = (tank.width, tank.depth), (0.0, 0.0)
        else:
            extent, centre = (tank.width, tank.height), (0.0, tank.height / 2)
        ppm = min(w / (extent[0] * margin), h / (extent[1] * margin))
        return cls(name=name, size=(int(w), int(h)), centre=centre, pixels_per_metre=ppm)

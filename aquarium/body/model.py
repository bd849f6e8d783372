"""The fish model: one shape, its control net, its tessellations and its silhouettes.

The same object serves the renderer (control nets per fish and per frame, constant vertex
weights per level of detail) and the extractor (silhouettes and outlines in the views).
"""

from __future__ import annotations

from functools import cached_property

import numpy as np

from aquarium.body import silhouette as _silhouette
from aquarium.body.fins import Fin, carp_fins, fin_arrays
from aquarium.body.levels import LEVELS, SILHOUETTE_LEVEL
from aquarium.body.mesh import FishMesh, build_mesh
from aquarium.body.net import BodyNet
from aquarium.body.shape import FishShape
from aquarium.views import OrthoView


def fin_detail(around: int) -> int:
    """The fin detail (0 fine .. 3 coarse) that suits a body of ``around`` columns."""
    return 0 if around >= 28 else 1 if around >= 14 else 2 if around >= 8 else 3


class FishModel:
    """A fish body of one :class:`FishShape`: control nets, meshes, silhouettes.

    Parameters
    ----------
    shape : size and profiles; the default is a 0.2 m carp.
    fins : the fin plates; the default is :func:`aquarium.body.fins.carp_fins`.
    levels : (along, around, fin detail) of each level of detail, finest first; the default
        is :data:`LEVELS`.
    """

    def __init__(
        self,
        shape: FishShape | None = None,
        fins: tuple[Fin, ...] | None = None,
        levels: tuple[tuple[int, int, int], ...] = LEVELS,
    ):
        self.shape = shape if shape is not None else FishShape()
        self.net = BodyNet(self.shape)
        self.fins = fins if fins is not None else carp_fins(self.net)
        self.level_specs = tuple(tuple(int(x) for x in level) for level in levels)
        if not self.level_specs:
            raise ValueError("a fish model needs at least one level of detail")
        self._meshes: dict[tuple[int, int, int], FishMesh] = {}

    @property
    def n_control(self) -> int:
        """Points in one flattened control net."""
        return self.net.n_control

    def control_nets(self, poses: np.ndarray, lengths: np.ndarray | None = None) -> np.ndarray:
        """World control nets (K, n_control, 3) float64, metres.

        Parameters
        ----------
        poses : (K, 9) (or (9,)) poses, radians.
        lengths : (K,) body lengths in metres, or None for ``shape.length``; each fish is
            scaled uniformly about its G.
        """
        return self.net.control_nets(poses, lengths)

    @cached_property
    def levels(self) -> list[FishMesh]:
        """Meshes from finest to coarsest (level of detail)."""
        return [self._build(*level) for level in self.level_specs]

    def mesh(self, level: int = 0) -> FishMesh:
        """The mesh of ``level`` (0 finest .. len(levels) - 1 coarsest)."""
        if not 0 <= level < len(self.level_specs):
            raise ValueError(f"level must be in 0..{len(self.level_specs) - 1}, got {level}")
        return self.levels[level]

    def mesh_for(self, along: int, around: int) -> FishMesh:
        """A mesh with ``along`` rows and ``around`` columns on the body; the fins' detail
        follows ``around`` (:func:`fin_detail`)."""
        return self._build(along, around, fin_detail(around))

    def _build(self, along: int, around: int, detail: int) -> FishMesh:
        key = (along, around, detail)
        if key not in self._meshes:
            fins = fin_arrays(self.net, self.fins, detail)
            self._meshes[key] = build_mesh(self.net, fins, along, around)
        return self._meshes[key]

    def silhouette(
        self,
        pose: np.ndarray,
        view: OrthoView,
        length: float | None = None,
        fins: bool = True,
        level: int = SILHOUETTE_LEVEL,
    ) -> np.ndarray:
        """Mask (h, w) uint8, 255 where the fish covers a pixel centre in ``view``.

        ``pose`` (9,) radians; ``length`` metres (None = shape.length). Filled from the
        triangles of mesh ``level`` facing the camera, the surface the renderer draws."""
        return _silhouette.fill_mask(self, pose, view, length, fins, level)

    def outline(
        self,
        pose: np.ndarray,
        view: OrthoView,
        length: float | None = None,
        fins: bool = True,
        level: int = SILHOUETTE_LEVEL,
    ) -> np.ndarray:
        """Outer boundary (M, 2) float64 of the silhouette in pixels (col, row), the pixel
        corners traced around the mask (``cv2.findContours`` of the largest region)."""
        return _silhouette.outline(self.silhouette(pose, view, length, fins, level))

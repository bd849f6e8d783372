"""The body's NURBS control net and how it follows the skeleton.

The body surface is a tensor-product NURBS: cubic and clamped along ``u`` (snout to joint 7),
rational quadratic and closed around ``v`` (four exact quarter arcs, see
:func:`aquarium.body.nurbs.ellipse_ring`). The control net is a stack of *rings*; ring ``r``
is an ellipse of half-axes ``(half_width[r], half_height[r])`` centred at station
``stations[r]`` on the bent skeleton polyline and oriented with its link. A ring stores 8
distinct points (the 9th of the quadratic circle repeats the first), so the flattened net has
``8 * n_rings`` points, ring-major: point ``8 r + j``.

Ring ``j`` = 0 lies on the fish's left (``v = 0``), 2 on the back (``v = 1/4``), 4 on the right
(``v = 1/2``), 6 on the belly (``v = 3/4``), so that ``cross(S_u, S_v)`` points out of the body.

The first and last rings have zero radius (the surface closes to a point at the snout and at
joint 7); the second ring sits at the snout station as well, and the second-to-last at joint 7,
which makes both ends round rather than pointed. Rings are placed at the Greville abscissae of
the ``u`` knots, so for a straight fish the body station at parameter ``u`` is ``u`` itself
(away from the two end caps) and ``u(joint 2) = 2/7``. Every ring whose basis function is
non-zero anywhere ahead of joint 2 belongs to the rigid head: it is placed along the head axis
(in the G, ry, rz frame only), even where its station lies a little behind joint 2, so the head
surface never deforms.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from aquarium.body import nurbs
from aquarium.body.shape import FishShape
from aquarium.body.skeleton import (
    G_STATION,
    JOINT_STATIONS,
    link_angles,
    link_directions,
)
from aquarium.pose import POSITION, RY, RZ, body_rotation

DEGREE_U = 3
DEGREE_V = 2
RING = 8  # distinct control points per ring
SMOOTHING = 0.5  # weight of the half-axis smoothness rows in the profile fit
# Interior knots along the body (stations); one sits exactly at joint 2 so that the head rings
# end there, and knots are denser where the profile curves most (snout, head base, peduncle).
INTERIOR_KNOTS_U = np.array(
    [0.06, 0.13, 0.2, G_STATION, 0.33, 0.38, 3 / 7, 0.5, 4 / 7, 0.64, 5 / 7, 0.8, 0.9, 0.95]
)


@dataclass(frozen=True)
class BodyNet:
    """Control-net layout of one :class:`FishShape` (stations, links, half-axes, knots).

    Attributes (R = number of rings)
    ----------
    shape : the fish shape it was fitted to.
    stations : (R,) ring stations, fractions of L.
    links : (R,) int, the skeleton link each ring rides on (0 = rigid head).
    half_width, half_height : (R,) ring half-axes in metres at ``shape.length``.
    """

    shape: FishShape

    @cached_property
    def knots_u(self) -> np.ndarray:
        """(R + 4,) clamped cubic knots along the body."""
        return nurbs.clamped_knots(INTERIOR_KNOTS_U, DEGREE_U)

    @cached_property
    def _ring(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return nurbs.ellipse_ring()

    @property
    def knots_v(self) -> np.ndarray:
        """(12,) knots around the body."""
        return self._ring[0]

    @property
    def ring_pattern(self) -> np.ndarray:
        """(8, 2) unit-square ring coordinates (along left, along up)."""
        return self._ring[1][:RING]

    @property
    def n_rings(self) -> int:
        return len(self.knots_u) - DEGREE_U - 1

    @property
    def n_control(self) -> int:
        """Points in one flattened control net."""
        return self.n_rings * RING

    @cached_property
    def weights(self) -> np.ndarray:
        """(R, 9) control-point weights of the surface (1 along u; 1, √2/2, … around)."""
        return np.broadcast_to(self._ring[2], (self.n_rings, 9)).copy()

    @cached_property
    def stations(self) -> np.ndarray:
        stations = nurbs.greville_abscissae(self.knots_u, DEGREE_U)
        stations[1] = 0.0  # round snout: the second ring stands at the tip
        stations[-2] = 1.0  # round peduncle end at joint 7
        return stations

    @cached_property
    def head_rings(self) -> np.ndarray:
        """(R,) bool: rings whose basis support reaches ahead of joint 2 (u < 2/7)."""
        return self.knots_u[: self.n_rings] < G_STATION

    @cached_property
    def links(self) -> np.ndarray:
        links = np.searchsorted(JOINT_STATIONS, self.stations, side="right") - 1
        links = np.clip(links, 0, len(JOINT_STATIONS) - 2)
        links[self.head_rings] = 0
        return links

    @cached_property
    def _half_axes(self) -> tuple[np.ndarray, np.ndarray]:
        return _fit_half_axes(self.knots_u, self.stations, self.shape)

    @property
    def half_width(self) -> np.ndarray:
        return self._half_axes[0]

    @property
    def half_height(self) -> np.ndarray:
        return self._half_axes[1]

    def point_index(self, ring: np.ndarray, j: np.ndarray) -> np.ndarray:
        """Flattened net index of ring point ``j`` (taken modulo 8) of ring ``ring``."""
        return np.asarray(ring) * RING + np.asarray(j) % RING

    def surface_basis(
        self, u: np.ndarray, v: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Rational basis at ``(u, v)`` (N,): ``index`` (N, 12) into the flattened net and
        ``R``, ``R_u``, ``R_v`` (N, 12) (see :func:`aquarium.body.nurbs.surface_basis`)."""
        index, r, r_u, r_v = nurbs.surface_basis(
            self.knots_u, DEGREE_U, self.knots_v, DEGREE_V, self.weights, u, v
        )
        ring, j = np.divmod(index, 9)
        return self.point_index(ring, j), r, r_u, r_v

    @cached_property
    def _centre_map(self) -> tuple[np.ndarray, np.ndarray]:
        """Ring centres are linear in the link directions: in the fish frame
        ``centre = C @ tail + snout · x`` with C (R, 5) in metres (at ``shape.length``) and
        ``snout`` (R,) m along the head axis x, non-zero for head rings only."""
        base = self.shape.length
        spans = np.diff(JOINT_STATIONS) * base
        links = self.links
        coefficients = np.zeros((self.n_rings, len(spans)))
        snout = np.zeros(self.n_rings)
        for r, k in enumerate(links):
            if k == 0:
                snout[r] = G_STATION * base  # the snout; the head axis starts there
            coefficients[r, 1:k] = spans[1:k]  # from G along the links ahead of ring r
            coefficients[r, k] = (self.stations[r] - JOINT_STATIONS[k]) * base
        return coefficients, snout

    @cached_property
    def _left_map(self) -> np.ndarray:
        """(R, 5): ring r's scaled left half-axis is its half width times its link's left."""
        return np.eye(len(JOINT_STATIONS) - 1)[self.links] * self.half_width[:, None]

    @cached_property
    def frame_pattern(self) -> np.ndarray:
        """(8, 3): ring point j = frame_pattern[j] @ frame, i.e. centre + cx·(a left) +
        cy·(b up) for a ring frame (centre, scaled left, scaled up)."""
        return np.concatenate([np.ones((RING, 1)), self.ring_pattern], axis=1)

    def pose_basis(self, poses: np.ndarray, lengths: np.ndarray | None = None) -> np.ndarray:
        """The 13 vectors (K, 13, 3) a fish's ring frames and control net are fixed
        combinations of (:attr:`frame_map`), for poses (K, 9) and optional body lengths (K,)
        metres: its five link directions (tail-wards) and their left sides, its x and y axes
        (all in the world, scaled by length / shape.length) and G (m)."""
        poses = np.atleast_2d(np.asarray(poses, dtype=np.float64))
        rotation = body_rotation(poses[:, RY], poses[:, RZ])  # (K, 3, 3) fish -> world
        if lengths is not None:
            scale = np.asarray(lengths, dtype=np.float64) / self.shape.length
            rotation = rotation * np.broadcast_to(scale, poses.shape[:1])[:, None, None]
        to_world = np.swapaxes(rotation, 1, 2)  # row vectors: world = local @ rotation^T
        tail, left = link_directions(link_angles(poses))  # (K, 5, 3) each, fish frame
        basis = np.empty((len(poses), 13, 3))
        basis[:, 0:5] = tail @ to_world
        basis[:, 5:10] = left @ to_world
        basis[:, 10:12] = to_world[:, 0:2]  # the fish's x and y axes
        basis[:, 12] = poses[:, POSITION]
        return basis

    def world_frames(self, poses: np.ndarray, lengths: np.ndarray | None = None) -> np.ndarray:
        """Ring frames in the world (K, R, 3, 3), metres, for poses (K, 9) and optional body
        lengths (K,) metres: rows are the ring centre, the scaled left half-axis ``a · left``
        and the scaled up half-axis ``b · up``; ring point j is ``pattern[j] @ frame``. The
        renderer assembles the points on the GPU from these (3 rows a ring instead of 8
        points)."""
        frames = self.frame_map @ self.pose_basis(poses, lengths)  # (K, 3 R, 3)
        return frames.reshape(len(frames), self.n_rings, 3, 3)

    def control_nets(self, poses: np.ndarray, lengths: np.ndarray | None = None) -> np.ndarray:
        """World control nets (K, 8 R, 3) float64, metres, for poses (K, 9) and optional
        per-fish body lengths (K,) metres (a uniform scale about G; None = shape.length)."""
        return self._net_map @ self.pose_basis(poses, lengths)

    @cached_property
    def frame_map(self) -> np.ndarray:
        """(3 R, 13): frame row ``3 r + i`` of every fish is this row times the fish's
        :meth:`pose_basis` (rows: centre, scaled left, scaled up of each ring)."""
        coefficients, snout = self._centre_map
        out = np.zeros((self.n_rings, 3, 13))
        out[:, 0, 0:5] = coefficients
        out[:, 0, 10] = snout
        out[:, 0, 12] = 1.0
        out[:, 1, 5:10] = self._left_map
        out[:, 2, 11] = self.half_height  # up is the fish's y for every link (no roll)
        return out.reshape(-1, 13)

    @cached_property
    def _net_map(self) -> np.ndarray:
        """(8 R, 13): net point ``8 r + j`` is ``pattern[j] @ frame r``, so this row times
        the fish's :meth:`pose_basis`."""
        frames = self.frame_map.reshape(self.n_rings, 3, 13)
        return (self.frame_pattern[None] @ frames).reshape(-1, 13)


def _fit_half_axes(
    knots: np.ndarray, stations: np.ndarray, shape: FishShape
) -> tuple[np.ndarray, np.ndarray]:
    """Ring half-axes (R,), (R,) such that the straight body's cross-sections follow the
    shape's width and height profiles (least squares over dense samples of u).

    For a straight fish the rings are coaxial and the u-weights are 1, so the cross-section at
    ``u`` is an exact ellipse at station ``Σ N_r(u) s_r`` with half-axes ``Σ N_r(u) a_r``: a
    linear problem in the half-axes. The end rings are held at zero so the body closes."""
    u = np.linspace(0.0, 1.0, 801)[1:-1]
    u = u[u < 0.97]  # let the round cap at joint 7 close on its own
    spans, values, _ = nurbs.basis_functions(knots, DEGREE_U, u)
    basis = np.zeros((len(u), len(stations)))
    columns = (spans - DEGREE_U)[:, None] + np.arange(DEGREE_U + 1)
    np.put_along_axis(basis, columns, values, axis=1)
    s = basis @ stations
    inner = basis[:, 1:-1]
    # A light penalty on the second differences of the half-axes keeps the rings from
    # wiggling where few samples constrain them (the caps).
    count = inner.shape[1]
    smooth = SMOOTHING * (
        np.eye(count)[:-2] - 2 * np.eye(count, k=1)[:-2] + np.eye(count, k=2)[:-2]
    )
    system = np.concatenate([inner, smooth])
    result = []
    for target in (shape.width(s) / 2, shape.height(s) / 2):
        rhs = np.concatenate([target, np.zeros(len(smooth))])
        solution, *_ = np.linalg.lstsq(system, rhs, rcond=None)
        result.append(np.concatenate([[0.0], np.maximum(solution, 0.0), [0.0]]))
    return result[0], result[1]

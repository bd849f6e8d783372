"""The ground-truth fish: a body deliberately unlike the extractor's model (aquarium/body/).

The extractor fits :class:`aquarium.body.shape.FishShape` (four straight links, a quarter-ellipse
and raised-cosine profile). Measuring it against its own model would hide the model mismatch that
real video has, so this fish differs in every part that shapes a silhouette:

- **Midline**: a C2 cubic spline (natural ends) through the pose's six skeleton joints,
  parametrised by their stations 0, 2, 3, 4, 5, 7 sevenths. It passes through every joint, so
  its chords between joints are exactly the pose's links and the truth's bends are exactly the
  angles between those chords; between joints it curves smoothly instead of kinking.
- **Profiles**: width and height follow a beta-shaped bump with a blunt snout
  (:func:`beta_profile`), peaking at other stations and with other proportions than the carp.
- **Fins**: a forked caudal fan on the tail tangent, a dorsal fin on the back that bends with
  the body, and a pair of pectoral paddles behind the head, all thin plates.

Everything is returned as planar quads (a triangle repeats a vertex), ready for painter's-order
filling by :mod:`aquarium.groundtruth.raster`.
"""

from __future__ import annotations

from dataclasses import dataclass, fields

import numpy as np
from scipy.interpolate import CubicSpline

from aquarium.body.skeleton import JOINT_STATIONS, joint_positions
from aquarium.pose import RY, RZ, body_rotation

# Part labels of each quad (the texture and the tests tell body from fins).
BODY, CAP, FIN = 0, 1, 2


@dataclass(frozen=True)
class TruthFish:
    """Size and shape of the ground-truth fish; lengths are fractions of ``length`` L (m).

    ``length`` is the standard length, snout to joint 7 (DESIGN.md); the caudal fin reaches
    ``caudal_length`` beyond it.
    """

    length: float = 0.2
    max_width: float = 0.115
    max_height: float = 0.21
    widest_at: float = 0.24
    tallest_at: float = 0.42
    width_sharpness: float = 1.7
    height_sharpness: float = 2.4
    peduncle_width: float = 0.28
    peduncle_height: float = 0.34
    caudal_length: float = 0.24
    caudal_span: float = 0.30
    caudal_notch: float = 0.13
    dorsal_from: float = 0.46
    dorsal_to: float = 0.66
    dorsal_height: float = 0.10
    pectoral_at: float = 0.31
    pectoral_length: float = 0.12
    pectoral_chord: float = 0.045
    fin_thickness: float = 0.008

    def __post_init__(self) -> None:
        if not self.length > 0:
            raise ValueError(f"TruthFish.length must be positive, got {self.length}")

    def width(self, s: np.ndarray) -> np.ndarray:
        """Full body width (m) at stations ``s`` (...,) in [0, 1]."""
        shape = beta_profile(s, self.widest_at, self.width_sharpness, self.peduncle_width)
        return self.length * self.max_width * shape

    def height(self, s: np.ndarray) -> np.ndarray:
        """Full body height (m) at stations ``s`` (...,) in [0, 1]."""
        shape = beta_profile(s, self.tallest_at, self.height_sharpness, self.peduncle_height)
        return self.length * self.max_height * shape


def beta_profile(s: np.ndarray, peak: float, sharpness: float, end: float) -> np.ndarray:
    """A normalised profile (...,): 0 at the snout, 1 at ``peak``, ``end`` at s = 1.

    ``(1 - end) * b(s) + end * sqrt(min(s / peak, 1))`` with ``b`` the beta bump
    ``s^(peak k) (1 - s)^((1 - peak) k)`` scaled to 1 at its maximum ``peak``: both terms rise
    to the peak and neither rises after it, so the maximum is exactly 1 at ``peak``.
    """
    s = np.clip(np.asarray(s, dtype=np.float64), 0.0, 1.0)
    a, b = peak * sharpness, (1.0 - peak) * sharpness
    bump = (s / peak) ** a * ((1.0 - s) / (1.0 - peak)) ** b
    return (1.0 - end) * bump + end * np.sqrt(np.minimum(s / peak, 1.0))


@dataclass(frozen=True)
class Midline:
    """The fish's smooth midline sampled at ``stations`` (M,) fractions of L.

    ``points`` (K, M, 3) world metres; ``tangent`` (K, M, 3) unit vectors towards the tail;
    ``up`` (K, 3) the fish's dorsal direction; ``left`` (K, M, 3) = tangent x up, normalised.
    """

    stations: np.ndarray
    points: np.ndarray
    tangent: np.ndarray
    up: np.ndarray
    left: np.ndarray


def midline(poses: np.ndarray, length: float, stations: np.ndarray) -> Midline:
    """The C2 spline midline of poses (K, 9) at ``stations`` (M,), which may exceed [0, 1]
    (beyond 1 the spline's end tangent is followed in a straight line, as a natural spline's
    zero end curvature suggests)."""
    poses = np.atleast_2d(np.asarray(poses, dtype=np.float64))
    stations = np.asarray(stations, dtype=np.float64)
    joints = joint_positions(poses, length)  # (K, 6, 3)
    spline = CubicSpline(JOINT_STATIONS, joints, axis=1, bc_type="natural")
    inside = np.clip(stations, 0.0, 1.0)
    points = spline(inside)
    slope = spline(inside, 1)
    beyond = stations - inside  # distance (in stations) past either end
    points = points + slope * beyond[None, :, None]
    tangent = slope / np.linalg.norm(slope, axis=-1, keepdims=True)
    up = body_rotation(poses[:, RY], poses[:, RZ])[:, :, 1]
    left = np.cross(tangent, up[:, None, :])
    left /= np.linalg.norm(left, axis=-1, keepdims=True)
    return Midline(stations, points, tangent, up, left)


@dataclass(frozen=True)
class Quads:
    """Planar polygons of K fish, every one a quad (a triangle repeats its last vertex).

    Attributes
    ----------
    points : (Q, 4, 3) float64, world metres; body and cap quads wind so that
        ``cross(p1 - p0, p3 - p0)`` points out of the body (fins are two-sided).
    part : (Q,) int, BODY, CAP or FIN.
    fish : (Q,) int, the fish each quad belongs to.
    s, theta : (Q,) float64, station (fraction of L) and angle around the body (radians, 0 on
        the left flank, pi/2 on the back), where the texture is looked up.
    """

    points: np.ndarray
    part: np.ndarray
    fish: np.ndarray
    s: np.ndarray
    theta: np.ndarray

    @staticmethod
    def concatenate(parts: list[Quads]) -> Quads:
        names = [f.name for f in fields(Quads)]
        return Quads(*(np.concatenate([getattr(q, name) for q in parts]) for name in names))

    def normals(self) -> np.ndarray:
        """Unit normals (Q, 3) from the diagonals, ``cross(p2 - p0, p3 - p1)``: outwards for
        the body and the cap, and exact for triangles and for quads whose first edge has
        collapsed (the snout's ring)."""
        p = self.points
        n = np.cross(p[:, 2] - p[:, 0], p[:, 3] - p[:, 1])
        norm = np.linalg.norm(n, axis=-1, keepdims=True)
        return n / np.maximum(norm, 1e-300)


def fish_quads(poses: np.ndarray, fish: TruthFish, stations: int = 72, around: int = 28) -> Quads:
    """Every surface of K fish at poses (K, 9): the body tube (``stations`` rings of
    ``around`` points), its end cap at the peduncle and the fins."""
    poses = np.atleast_2d(np.asarray(poses, dtype=np.float64))
    k = len(poses)
    # Rings dense at the snout, where the radius changes fastest.
    s = (1.0 - np.cos(np.linspace(0.0, np.pi / 2, stations))) ** 0.7
    s = s / s[-1]
    line = midline(poses, fish.length, s)
    theta = np.linspace(0.0, 2 * np.pi, around + 1)
    half_w = fish.width(s)[None, :, None, None] / 2
    half_h = fish.height(s)[None, :, None, None] / 2
    ring = (
        line.points[:, :, None, :]
        + half_w * np.cos(theta)[None, None, :, None] * line.left[:, :, None, :]
        + half_h * np.sin(theta)[None, None, :, None] * line.up[:, None, None, :]
    )  # (K, M, R + 1, 3)
    # Quad (i, j): ring i -> i + 1 along the body, angle j -> j + 1 around it.
    body = np.stack(
        [ring[:, :-1, :-1], ring[:, 1:, :-1], ring[:, 1:, 1:], ring[:, :-1, 1:]], axis=3
    ).reshape(-1, 4, 3)
    mid_s = np.broadcast_to(((s[:-1] + s[1:]) / 2)[None, :, None], (k, stations - 1, around))
    mid_t = np.broadcast_to(((theta[:-1] + theta[1:]) / 2)[None, None, :], mid_s.shape)
    parts = [
        Quads(
            body,
            np.full(len(body), BODY),
            np.repeat(np.arange(k), (stations - 1) * around),
            mid_s.reshape(-1),
            mid_t.reshape(-1),
        ),
        _cap(ring[:, -1], line.points[:, -1]),
        _fins(poses, fish),
    ]
    return Quads.concatenate(parts)


def _cap(ring: np.ndarray, centre: np.ndarray) -> Quads:
    """The end cap at joint 7: a fan of triangles from the centre to the last ring (K, R+1, 3)."""
    k, r = ring.shape[0], ring.shape[1] - 1
    c = np.broadcast_to(centre[:, None, :], (k, r, 3))
    tri = np.stack([c, ring[:, 1:], ring[:, :-1], ring[:, :-1]], axis=2).reshape(-1, 4, 3)
    n = len(tri)
    return Quads(tri, np.full(n, CAP), np.repeat(np.arange(k), r), np.ones(n), np.zeros(n))


def _plate(hub: np.ndarray, boundary: np.ndarray, thickness: float, normal: np.ndarray):
    """A thin plate: the closed outline ``boundary`` (K, P, 3), star-shaped from ``hub`` (K, 3),
    as two fans offset by +-thickness/2 along ``normal`` (K, 3) plus the rim between them.
    Returns (K, 3P, 4, 3)."""
    offset = 0.5 * thickness * normal[:, None, :]
    quads = []
    for side in (offset, -offset):
        ring = boundary + side
        centre = np.broadcast_to((hub[:, None, :] + side), ring.shape)
        nxt = np.roll(ring, -1, axis=1)
        quads.append(np.stack([centre, ring, nxt, nxt], axis=2))
    top, bottom = boundary + offset, boundary - offset
    rim = np.stack([top, np.roll(top, -1, axis=1), np.roll(bottom, -1, axis=1), bottom], axis=2)
    return np.concatenate([*quads, rim], axis=1)


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _fins(poses: np.ndarray, fish: TruthFish) -> Quads:
    """Caudal, dorsal and two pectoral fins of K fish, as thin plates."""
    k, length = len(poses), fish.length
    thickness = fish.fin_thickness * length
    plates, stations = [], []

    # Caudal: in the fish's vertical plane through the tail tangent, forked.
    tail = midline(poses, length, np.array([1.0]))
    base, t, up = tail.points[:, 0], tail.tangent[:, 0], tail.up
    half_ped = float(fish.height(np.array(1.0))) / 2
    half_span = fish.caudal_span * length / 2
    along = length * np.array([0.0, fish.caudal_length, fish.caudal_notch, fish.caudal_length, 0])
    rise = np.array([half_ped, half_span, 0.0, -half_span, -half_ped])
    boundary = base[:, None] + along[None, :, None] * t[:, None] + rise[None, :, None] * up[:, None]
    plates.append(_plate(base, boundary, thickness, tail.left[:, 0]))
    stations.append(1.0 + fish.caudal_length / 2)

    # Dorsal: its base follows the back between two stations, so it bends with the body.
    base_s = np.linspace(fish.dorsal_from, fish.dorsal_to, 6)
    back = midline(poses, length, base_s)
    base_pts = back.points + (fish.height(base_s) / 2)[None, :, None] * back.up[:, None]
    tall = length * fish.dorsal_height
    front_tip = base_pts[:, 1] + tall * back.up + 0.5 * tall * back.tangent[:, 1]
    rear_tip = base_pts[:, -1] + 0.45 * tall * back.up + 0.6 * tall * back.tangent[:, -1]
    boundary = np.concatenate([base_pts, rear_tip[:, None], front_tip[:, None]], axis=1)
    hub = base_pts.mean(axis=1)
    plates.append(_plate(hub, boundary, thickness, _unit(back.left.mean(axis=1))))
    stations.append((fish.dorsal_from + fish.dorsal_to) / 2)

    # Pectorals: paddles hinged low on each flank, swept back, out and down.
    root_s = np.array([fish.pectoral_at, fish.pectoral_at + fish.pectoral_chord])
    root = midline(poses, length, root_s)
    droop = np.radians(-35.0)
    for side in (1.0, -1.0):
        offset = (
            side * (fish.width(root_s) / 2 * np.cos(droop))[None, :, None] * root.left
            + (fish.height(root_s) / 2 * np.sin(droop))[None, :, None] * root.up[:, None]
        )
        roots = root.points + offset  # (K, 2, 3)
        reach = _unit(0.75 * root.tangent[:, 0] + side * 0.55 * root.left[:, 0] - 0.35 * root.up)
        tip_a = roots[:, 0] + length * fish.pectoral_length * reach
        tip_b = roots[:, 1] + 0.8 * length * fish.pectoral_length * reach
        boundary = np.stack([roots[:, 0], roots[:, 1], tip_b, tip_a], axis=1)
        normal = _unit(np.cross(roots[:, 1] - roots[:, 0], reach))
        plates.append(_plate(roots.mean(axis=1), boundary, thickness, normal))
        stations.append(fish.pectoral_at)

    counts = [p.shape[1] for p in plates]
    n = k * sum(counts)
    # A plate (K, Q_p, 4, 3) flattens fish-major.
    fish_index = np.concatenate([np.repeat(np.arange(k), c) for c in counts])
    s = np.concatenate([np.full(k * c, st) for c, st in zip(counts, stations, strict=True)])
    points = np.concatenate([p.reshape(-1, 4, 3) for p in plates])
    return Quads(points, np.full(n, FIN), fish_index, s, np.zeros(n))

"""Where the scenery stands: a pure function of the tank and a seed (no GL here).

Everything hard (rocks, driftwood, the air stone) lies in the *floor band*, a slab of the tank
``floor_band_height(tank)`` high above the gravel; the plants stand in the *back band* along the
back glass (``z = tank.lower[2]``, DESIGN.md) and as low tufts in the floor band. The fish's
swimmable box is cleared of both bands' keep-out boxes (:func:`keep_out_boxes`, used by
:mod:`aquarium.motion.keep_out`), so no fish needs to steer round anything.

Array shapes are stated per field; lengths are metres, angles radians.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from aquarium.render.features import SceneFeatures
from aquarium.tank import Tank

# The air stone lies on the floor near the back left corner, this fraction of the half width
# and half depth away from the centre.
AIR_STONE_X_FRACTION = -0.80
AIR_STONE_Z_FRACTION = -0.62
AIR_STONE_RADIUS_M = 0.018  # a squat cylinder 3.6 cm across
AIR_STONE_HEIGHT_M = 0.016

# Hard scenery stays below this fraction of the water's height (and below FLOOR_BAND_MAX_M).
FLOOR_BAND_FRACTION = 0.17
FLOOR_BAND_MAX_M = 0.08
# Tall plants stand within this fraction of the depth from the back glass (at most BACK_BAND_MAX_M).
BACK_BAND_FRACTION = 0.16
BACK_BAND_MAX_M = 0.075
# Tall plants reach at most this fraction of the water's height.
PLANT_MAX_HEIGHT_FRACTION = 0.72

# Leaf motion, shared with shaders/plant.vert through uniforms (scenery_pass.py): the tip of a
# leaf of height h sways up to SWAY_M * (h / 0.3 m) along x and a third of that along z, and a
# passing fish pushes it up to PUSH_M away, never forwards (+z: the fish are in front of the
# plants) and never through the glass; the bend grows with the square of the height along the
# leaf, so no point of a leaf moves further than its tip.
SWAY_M = 0.022
PUSH_M = 0.035
PUSH_RADIUS_M = 0.09  # a fish's G within this distance of a leaf point pushes it
PUSHING_FISH = 8  # how many fish (the nearest to the plants) push leaves each frame
LEAF_SEGMENTS = 7  # a leaf is a ribbon of this many quads from base to tip
WOOD_KNOT = 0.12  # the driftwood's knots swell its radius by up to this fraction


@dataclass(frozen=True)
class Rock:
    """One rock: an ellipsoid of ``radii`` (3,) around ``centre`` (3,), turned by ``yaw`` about
    y, its surface displaced by seeded noise (``seed``) of relative size ``roughness``;
    ``colour`` (3,) its base albedo."""

    centre: np.ndarray
    radii: np.ndarray
    yaw: float
    roughness: float
    seed: int
    colour: np.ndarray


@dataclass(frozen=True)
class Driftwood:
    """A branch lying on the gravel: the centreline ``path`` (n, 3) and its ``radius`` (n,) at
    each point, and one side branch off it (``branch_path`` (m, 3), ``branch_radius`` (m,))."""

    path: np.ndarray
    radius: np.ndarray
    branch_path: np.ndarray
    branch_radius: np.ndarray
    seed: int


@dataclass(frozen=True)
class Plants:
    """P leaves, each a ribbon bent in the vertex shader: ``base`` (P, 3) where it leaves the
    gravel, ``height`` (P,), ``width`` (P,) at the base, ``lean`` (P, 2) the horizontal offset
    (x, z) of its tip at rest (the leaf curves into it), ``phase`` (P,) of its sway, ``colour``
    (P, 3) albedo, ``cluster`` (P,) int the plant it belongs to."""

    base: np.ndarray
    height: np.ndarray
    width: np.ndarray
    lean: np.ndarray
    phase: np.ndarray
    colour: np.ndarray
    cluster: np.ndarray

    def __len__(self) -> int:
        return len(self.height)

    def reach(self) -> np.ndarray:
        """(P, 2) the farthest each leaf's points get from its base: along x either way, and
        forwards along +z (lean, sway, a fish's push and half the width, from the bend
        ``plant.vert`` applies; backwards the glass stops them)."""
        sway = SWAY_M * self.height / 0.3
        half = self.width / 2
        return np.stack([np.abs(self.lean[:, 0]) + sway + PUSH_M + half,
                         np.maximum(self.lean[:, 1], 0.0) + sway / 3 + half], axis=1)

    def bounds(self, tank: Tank) -> np.ndarray:
        """(P, 2, 3) the box each leaf stays in, lower and upper corner (m), in ``tank``
        (whose glass the shader keeps the leaves from crossing)."""
        reach = self.reach()
        lower = self.base - np.stack([reach[:, 0], np.zeros(len(self)), reach[:, 0]], axis=1)
        upper = self.base + np.stack([reach[:, 0], self.height, reach[:, 1]], axis=1)
        return np.stack([np.maximum(lower, tank.lower), np.minimum(upper, tank.upper)], axis=1)

    def cluster_bounds(self, tank: Tank) -> np.ndarray:
        """(C, 2, 3) the box round each plant's leaves' boxes."""
        boxes = self.bounds(tank)
        return np.array([[boxes[self.cluster == c, 0].min(axis=0),
                          boxes[self.cluster == c, 1].max(axis=0)]
                         for c in np.unique(self.cluster)])


@dataclass(frozen=True)
class SceneryLayout:
    """Everything on the floor of one tank (see :func:`scenery_layout`)."""

    tank: Tank
    rocks: tuple[Rock, ...]
    driftwood: Driftwood
    plants: Plants
    air_stone: np.ndarray  # (3,) the middle of its top face


def air_stone_position(tank: Tank) -> np.ndarray:
    """(3,) float64: the middle of the air stone's top face (m); bubbles rise from here."""
    return np.array([
        AIR_STONE_X_FRACTION * tank.width / 2,
        AIR_STONE_HEIGHT_M,
        AIR_STONE_Z_FRACTION * tank.depth / 2,
    ])


def floor_band_height(tank: Tank) -> float:
    """How high (m) above the floor the hard scenery may reach."""
    return min(FLOOR_BAND_FRACTION * tank.height, FLOOR_BAND_MAX_M)


def back_band_depth(tank: Tank) -> float:
    """How far (m) from the back glass the tall plants may reach."""
    return min(BACK_BAND_FRACTION * tank.depth, BACK_BAND_MAX_M)


def scenery_layout(tank: Tank, seed: int = 0) -> SceneryLayout:
    """The rocks, driftwood, plants and air stone of ``tank``, the same for the same seed."""
    rng = np.random.default_rng([seed, 0x5CE4E])
    band = floor_band_height(tank)
    return SceneryLayout(
        tank=tank,
        rocks=_rocks(tank, band, rng),
        driftwood=_driftwood(tank, band, rng),
        plants=_plants(tank, band, rng),
        air_stone=air_stone_position(tank),
    )


# Rock groups as (x, z) fractions of the half width / half depth, and sizes as fractions of
# the floor band: a group of three at the back right, a pair at the front left, one in front
# of the air stone. The largest rocks stand back, where they hide the least.
_ROCK_SPOTS = np.array([
    # x,     z,    size
    [0.55, -0.45, 1.00],
    [0.75, -0.15, 0.70],
    [0.38, -0.05, 0.45],
    [-0.45, 0.35, 0.80],
    [-0.25, 0.55, 0.45],
    [-0.55, -0.25, 0.55],
    [0.05, -0.55, 0.60],
])
ROCK_COLOURS = np.array([
    [0.55, 0.53, 0.50],  # grey granite
    [0.62, 0.52, 0.40],  # sandstone
    [0.40, 0.40, 0.42],  # slate
])


def _rocks(tank: Tank, band: float, rng: np.random.Generator) -> tuple[Rock, ...]:
    rocks = []
    half = np.array([tank.width / 2, tank.depth / 2])
    for x, z, size in _ROCK_SPOTS:
        roughness = rng.uniform(0.20, 0.28)
        # Rocks are wider than tall; the noise can lift the top by (1 + roughness), and the
        # centre sits below the gravel so the rock's top is at most ``size * band``.
        ry = size * band / (1 + roughness) * rng.uniform(1.3, 1.6)
        rx, rz = ry * rng.uniform(1.2, 1.8), ry * rng.uniform(1.0, 1.5)
        sunk = ry * (1 + roughness) - size * band  # how far the centre lies below y = 0
        centre = np.array([x * half[0] + rng.uniform(-0.02, 0.02), -sunk,
                           z * half[1] + rng.uniform(-0.01, 0.01)])
        colour = ROCK_COLOURS[rng.integers(len(ROCK_COLOURS))] * rng.uniform(0.9, 1.1)
        rocks.append(Rock(centre=centre, radii=np.array([rx, ry, rz]),
                          yaw=float(rng.uniform(0, np.pi)), roughness=float(roughness),
                          seed=int(rng.integers(2**31)), colour=colour))
    return tuple(rocks)


def _driftwood(tank: Tank, band: float, rng: np.random.Generator) -> Driftwood:
    # A branch across the front right of the floor, its thick end resting on the gravel and
    # its thin end lifted a little, bowed sideways; a side branch rises towards the back.
    n = 12
    s = np.linspace(0.0, 1.0, n)
    x = tank.width * (-0.02 + 0.36 * s)
    z = tank.depth * (0.26 - 0.18 * s + 0.10 * np.sin(np.pi * s))
    thick = 0.36 * band
    radius = thick * (1.0 - 0.55 * s) * (1 + 0.10 * np.sin(11 * s + rng.uniform(0, 6)))
    y = radius * 0.7 + 0.35 * band * s**2
    path = np.stack([x, y, z], axis=1)
    m = 6
    t = np.linspace(0.0, 1.0, m)
    start = path[4]
    direction = np.array([0.55, 0.0, -0.85])
    branch_radius = radius[4] * 0.65 * (1.0 - 0.6 * t)
    top = 0.8 * band - branch_radius[-1]
    branch = start + np.outer(t, direction * 0.30 * tank.depth)
    branch[:, 1] = start[1] + (top - start[1]) * np.sin(0.5 * np.pi * t)
    return Driftwood(path=path, radius=radius, branch_path=branch, branch_radius=branch_radius,
                     seed=int(rng.integers(2**31)))


LEAF_GREENS = np.array([
    [0.24, 0.55, 0.16],
    [0.34, 0.66, 0.20],
    [0.18, 0.44, 0.18],
    [0.46, 0.62, 0.18],
])


def _plants(tank: Tank, band: float, rng: np.random.Generator) -> Plants:
    back = tank.lower[2]
    depth = back_band_depth(tank)
    tall_max = PLANT_MAX_HEIGHT_FRACTION * tank.height
    clusters = []
    # Tall clusters along the back glass: (x fraction of the half width, leaves, height).
    for cx, count, height in ((-0.30, 14, 1.0), (0.15, 10, 0.75), (0.85, 12, 0.9),
                              (-0.62, 9, 0.6)):
        clusters.append((cx, count, height * tall_max, True))
    # Low tufts on the floor, short enough for the floor band.
    for cx, cz in ((-0.80, 0.55), (0.10, 0.70), (0.62, 0.62), (-0.05, -0.10)):
        clusters.append((cx, 9, 0.0, (cz,)))
    base, height, width, lean, phase, colour, cluster = [], [], [], [], [], [], []
    for number, (cx, count, tall, where) in enumerate(clusters):
        is_tall = where is True
        for _ in range(count):
            if is_tall:
                h = tall * rng.uniform(0.55, 1.0)
                w = rng.uniform(0.016, 0.026)
                # Leaves lean forwards and sideways, but their tips stay in the back band
                # (with the sway and push of Plants.reach) and inside the tank.
                lz = rng.uniform(0.05, 0.3) * depth
                lx = rng.uniform(-0.08, 0.08)
                bz = back + 0.01 + rng.uniform(0.0, 0.2) * depth
            else:
                h = band * rng.uniform(0.45, 0.75)
                w = rng.uniform(0.008, 0.012)
                lz = rng.uniform(-0.015, 0.015)
                lx = rng.uniform(-0.015, 0.015)
                bz = where[0] * tank.depth / 2 + rng.uniform(-0.02, 0.02)
            bx = cx * tank.width / 2 + rng.uniform(-0.035, 0.035)
            base.append((bx, 0.0, bz))
            height.append(h)
            width.append(w)
            lean.append((lx, lz))
            phase.append(rng.uniform(0, 2 * np.pi))
            colour.append(LEAF_GREENS[rng.integers(len(LEAF_GREENS))] * rng.uniform(0.85, 1.15))
            cluster.append(number)
    plants = Plants(base=np.array(base), height=np.array(height), width=np.array(width),
                    lean=np.array(lean), phase=np.array(phase), colour=np.array(colour),
                    cluster=np.array(cluster))
    return _inside(plants, tank, band, depth)


def _inside(plants: Plants, tank: Tank, band: float, depth: float) -> Plants:
    """Move leaves whose swept reach would leave the tank or their band back inside it."""
    reach = plants.reach()
    base = plants.base.copy()
    margin = 0.004
    base[:, 0] = np.clip(base[:, 0], tank.lower[0] + reach[:, 0] + margin,
                         tank.upper[0] - reach[:, 0] - margin)
    tall = plants.height > band
    lo = np.where(tall, tank.lower[2] + margin, tank.lower[2] + reach[:, 0] + margin)
    hi = np.where(tall, tank.lower[2] + depth - reach[:, 1], tank.upper[2] - reach[:, 1] - margin)
    base[:, 2] = np.clip(base[:, 2], lo, np.maximum(lo, hi))
    return replace(plants, base=base)


def keep_out_boxes(layout: SceneryLayout) -> np.ndarray:
    """(m, 2, 3) boxes, lower and upper corner (m), that hold all the scenery: one a rock (its
    noise lifts the surface by at most ``roughness`` of the radii, in any turn), the driftwood
    and its branch, the air stone and one a leaf (:meth:`Plants.bounds`). Fish keep out of
    them (:mod:`aquarium.motion.keep_out`)."""
    boxes = []
    for rock in layout.rocks:
        r = rock.radii * (1 + rock.roughness)
        horizontal = max(r[0], r[2])
        half = np.array([horizontal, r[1], horizontal])
        boxes.append((rock.centre - half, rock.centre + half))
    wood = layout.driftwood
    for path, radius in ((wood.path, wood.radius), (wood.branch_path, wood.branch_radius)):
        # The bark's knots swell the radius by up to WOOD_KNOT (see meshes.tube_mesh).
        r = (radius * (1 + WOOD_KNOT))[:, None]
        boxes.append(((path - r).min(axis=0), (path + r).max(axis=0)))
    stone = layout.air_stone
    half = np.array([AIR_STONE_RADIUS_M, 0.0, AIR_STONE_RADIUS_M])
    boxes.append((stone - half - [0.0, AIR_STONE_HEIGHT_M, 0.0], stone + half))
    boxes += [tuple(b) for b in layout.plants.bounds(layout.tank)]
    out = np.array(boxes, dtype=np.float64)
    # Nothing below the gravel matters to a fish.
    out[:, 0, 1] = np.maximum(out[:, 0, 1], layout.tank.lower[1])
    return out


def scenery_keep_out(tank: Tank, seed: int = 0) -> np.ndarray:
    """(m, 2, 3) the keep-out boxes of ``scenery_layout(tank, seed)``."""
    return keep_out_boxes(scenery_layout(tank, seed))


def scene_keep_out(features: SceneFeatures, tank: Tank, seed: int = 0) -> np.ndarray | None:
    """The keep-out boxes (m, 2, 3) fish avoid in a scene drawn with ``features``, or None when
    it draws neither scenery nor plants (the fish then have the whole tank, as before)."""
    if not (features.scenery or features.plants):
        return None
    return scenery_keep_out(tank, seed)

"""The scenery's meshes, built with numpy from the layout (no GL here).

Every mesh is indexed: ``Mesh.positions`` (V, 3) m, ``normals`` (V, 3) unit, ``colours``
(V, 3) albedo 0..1, ``triangles`` (T, 3) int32 wound counter-clockwise seen from outside.
Colour varies per vertex because the scenery is lit per vertex (fill is what a software
rasteriser pays for, docs/GL-NOTES.md), so a texture would add cost for detail the vertex
spacing cannot show anyway.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aquarium.render.scenery.layout import (
    AIR_STONE_HEIGHT_M,
    AIR_STONE_RADIUS_M,
    LEAF_SEGMENTS,
    WOOD_KNOT,
    Driftwood,
    Rock,
    SceneryLayout,
)

# Icosphere subdivisions: 1280 triangles for rocks wider than LARGE_ROCK_M, 320 for the rest
# (about as many pixels per triangle either way at 1280x720).
LARGE_ROCK_M = 0.07
NOISE_WAVES = 24  # sine waves summed into a rock's displacement
WOOD_SIDES = 10


@dataclass(frozen=True)
class Mesh:
    positions: np.ndarray
    normals: np.ndarray
    colours: np.ndarray
    triangles: np.ndarray

    def interleaved(self) -> np.ndarray:
        """(V, 9) float32 rows of position, normal, colour (the vertex buffer)."""
        return np.hstack([self.positions, self.normals, self.colours]).astype(np.float32)


def merge(meshes: list[Mesh]) -> Mesh:
    """One mesh holding all of ``meshes`` (one draw call)."""
    offsets = np.cumsum([0] + [len(m.positions) for m in meshes[:-1]])
    return Mesh(
        positions=np.vstack([m.positions for m in meshes]),
        normals=np.vstack([m.normals for m in meshes]),
        colours=np.vstack([m.colours for m in meshes]),
        triangles=np.vstack([m.triangles + o for m, o in zip(meshes, offsets, strict=True)])
        .astype(np.int32),
    )


def vertex_normals(positions: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """(V, 3) unit normals: the area-weighted mean of the faces round each vertex."""
    a, b, c = (positions[triangles[:, i]] for i in range(3))
    face = np.cross(b - a, c - a)  # length = twice the area: area weighting for free
    normals = np.zeros_like(positions)
    for i in range(3):
        np.add.at(normals, triangles[:, i], face)
    return normals / np.linalg.norm(normals, axis=1, keepdims=True)


def icosphere(subdivisions: int) -> tuple[np.ndarray, np.ndarray]:
    """A unit sphere: vertices (V, 3) and counter-clockwise triangles (20 * 4**s, 3)."""
    t = (1 + 5**0.5) / 2
    vertices = [(-1, t, 0), (1, t, 0), (-1, -t, 0), (1, -t, 0), (0, -1, t), (0, 1, t),
                (0, -1, -t), (0, 1, -t), (t, 0, -1), (t, 0, 1), (-t, 0, -1), (-t, 0, 1)]
    faces = [(0, 11, 5), (0, 5, 1), (0, 1, 7), (0, 7, 10), (0, 10, 11), (1, 5, 9), (5, 11, 4),
             (11, 10, 2), (10, 7, 6), (7, 1, 8), (3, 9, 4), (3, 4, 2), (3, 2, 6), (3, 6, 8),
             (3, 8, 9), (4, 9, 5), (2, 4, 11), (6, 2, 10), (8, 6, 7), (9, 8, 1)]
    points = [np.array(v, dtype=np.float64) / np.linalg.norm(v) for v in vertices]
    for _ in range(subdivisions):
        middles: dict[tuple[int, int], int] = {}
        finer = []
        for a, b, c in faces:
            ab, bc, ca = (_middle(points, middles, i, j) for i, j in ((a, b), (b, c), (c, a)))
            finer += [(a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca)]
        faces = finer
    return np.array(points), np.array(faces, dtype=np.int32)


def _middle(points: list, middles: dict[tuple[int, int], int], i: int, j: int) -> int:
    """The index of the unit point halfway between points i and j, added once per edge."""
    key = (min(i, j), max(i, j))
    if key not in middles:
        m = points[i] + points[j]
        points.append(m / np.linalg.norm(m))
        middles[key] = len(points) - 1
    return middles[key]


def sine_noise(directions: np.ndarray, seed: int, waves: int = NOISE_WAVES) -> np.ndarray:
    """Smooth noise (n,) in [-1, 1] over unit ``directions`` (n, 3): a seeded sum of plane
    waves whose amplitude falls with frequency (broad lumps, then facets), normalised by the
    sum of the amplitudes so it never leaves [-1, 1]."""
    rng = np.random.default_rng(seed)
    axes = rng.standard_normal((waves, 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    frequency = rng.uniform(1.0, 9.0, waves)
    amplitude = frequency**-0.8
    phase = rng.uniform(0, 2 * np.pi, waves)
    value = np.sin(directions @ (axes * frequency[:, None]).T + phase) @ amplitude
    return value / amplitude.sum()


def rock_mesh(rock: Rock) -> Mesh:
    """A noise-displaced, turned ellipsoid; darker in its crevices, greener on top (algae).
    Triangles wholly under the gravel (y < 0) are left out."""
    unit, triangles = icosphere(3 if rock.radii.max() > LARGE_ROCK_M else 2)
    noise = sine_noise(unit, rock.seed)
    # Ridged noise (creased where it crosses zero) reads as cracked stone rather than a blob.
    bump = 1.0 - 2.0 * np.abs(noise) ** 0.7
    local = unit * (1 + rock.roughness * bump)[:, None] * rock.radii
    c, s = np.cos(rock.yaw), np.sin(rock.yaw)
    turn = np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])
    positions = local @ turn.T + rock.centre
    normals = vertex_normals(positions, triangles)
    grain = sine_noise(unit * 6.0, rock.seed + 1)  # faster variation: mineral speckle
    strata = np.sin(local[:, 1] / rock.radii[1] * 9.0 + 2.0 * grain)  # bedding planes
    shade = 0.58 + 0.42 * (bump + 1) / 2 + 0.16 * grain + 0.06 * strata  # crevices darker
    # Darker where the rock meets the gravel: little light reaches in under it.
    lift = np.clip((positions[:, 1] + 0.004) / (0.35 * rock.radii[1]), 0.0, 1.0)
    shade *= 0.55 + 0.45 * lift
    colours = rock.colour * shade[:, None]
    algae = np.clip((normals[:, 1] - 0.75) / 0.25, 0, 1) * 0.3
    colours = colours * (1 - algae[:, None]) + np.array([0.25, 0.34, 0.15]) * algae[:, None]
    return Mesh(positions, normals, np.clip(colours, 0, 1), triangles)


def tube_mesh(path: np.ndarray, radius: np.ndarray, sides: int, seed: int) -> Mesh:
    """A closed-ended tube round ``path`` (n, 3) of ``radius`` (n,), bark-coloured: grey-brown
    with streaks along its length (driftwood bleaches along its grain)."""
    n = len(path)
    tangent = np.gradient(path, axis=0)
    tangent /= np.linalg.norm(tangent, axis=1, keepdims=True)
    # A rotation-minimising frame: each side vector is the previous one with its tangent
    # component removed, so the rings do not twist.
    side = np.cross(tangent[0], [0.0, 1.0, 0.0])
    if np.linalg.norm(side) < 1e-6:
        side = np.cross(tangent[0], [1.0, 0.0, 0.0])
    frames = []
    for t in tangent:
        side = side - t * (side @ t)
        side /= np.linalg.norm(side)
        frames.append((side, np.cross(t, side)))
    angle = np.linspace(0, 2 * np.pi, sides, endpoint=False)
    rng = np.random.default_rng(seed)
    knot = 1 + WOOD_KNOT * np.sin(np.outer(np.linspace(0, 7, n), [1.0]) + rng.uniform(0, 6, sides))
    rings = np.array([
        [p + r * k * (np.cos(a) * u + np.sin(a) * v) for a, k in zip(angle, knots, strict=True)]
        for p, r, (u, v), knots in zip(path, radius, frames, knot, strict=True)
    ])  # (n, sides, 3)
    positions = np.vstack([rings.reshape(-1, 3), path[0], path[-1]])
    ring = np.arange(sides)
    nxt = (ring + 1) % sides
    tris = []
    for i in range(n - 1):
        a, b = i * sides + ring, i * sides + nxt
        c, d = (i + 1) * sides + nxt, (i + 1) * sides + ring
        tris += [np.stack([a, d, c], 1), np.stack([a, c, b], 1)]
    start, end = n * sides, n * sides + 1
    tris.append(np.stack([np.full(sides, start), ring, nxt], 1))
    tris.append(np.stack([np.full(sides, end), (n - 1) * sides + nxt, (n - 1) * sides + ring], 1))
    triangles = np.vstack(tris).astype(np.int32)
    if _winding_inward(positions, triangles, path):
        triangles = triangles[:, ::-1].copy()
    normals = vertex_normals(positions, triangles)
    along = np.concatenate([np.repeat(np.linspace(0, 1, n), sides), [0.0, 1.0]])
    around = np.concatenate([np.tile(angle, n), [0.0, 0.0]])
    # The grain: grooves along the wood that wander a little, and knots (darker) where the
    # radius swells.
    groove = np.sin(5 * around + 3 * np.sin(6 * along + rng.uniform(0, 6)))
    swelling = np.concatenate([knot.ravel() - 1, [0.0, 0.0]]) / WOOD_KNOT
    # Bleached grey-brown, the grain's ridges lighter than its grooves.
    base = np.array([0.58, 0.50, 0.40]) * (1.05 - 0.2 * along)[:, None]
    colours = base * (0.82 + 0.18 * groove - 0.12 * np.clip(swelling, 0, 1))[:, None]
    return Mesh(positions, normals, np.clip(colours, 0, 1), triangles)


def _winding_inward(positions: np.ndarray, triangles: np.ndarray, path: np.ndarray) -> bool:
    """Whether most faces' normals point towards the tube's centreline."""
    a, b, c = (positions[triangles[:, i]] for i in range(3))
    centre = (a + b + c) / 3
    nearest = path[np.argmin(np.linalg.norm(centre[:, None] - path[None], axis=2), axis=1)]
    outward = np.einsum("ij,ij->i", np.cross(b - a, c - a), centre - nearest)
    return np.count_nonzero(outward < 0) > len(outward) / 2


def driftwood_mesh(wood: Driftwood) -> Mesh:
    return merge([tube_mesh(wood.path, wood.radius, WOOD_SIDES, wood.seed),
                  tube_mesh(wood.branch_path, wood.branch_radius, WOOD_SIDES - 2, wood.seed + 1)])


def air_stone_mesh(top_centre: np.ndarray, sides: int = 16) -> Mesh:
    """A squat cylinder of porous grey-blue stone standing on the floor."""
    angle = np.linspace(0, 2 * np.pi, sides, endpoint=False)
    rim = np.stack([np.cos(angle), np.zeros(sides), np.sin(angle)], 1) * AIR_STONE_RADIUS_M
    bottom = top_centre - [0.0, AIR_STONE_HEIGHT_M, 0.0]
    ring = np.arange(sides)
    nxt = (ring + 1) % sides
    # Side: its own vertices with horizontal normals; top: a fan with upward normals.
    side_positions = np.vstack([bottom + rim, top_centre + rim])
    side_normals = np.vstack([rim, rim]) / AIR_STONE_RADIUS_M
    side = np.vstack([np.stack([ring, sides + nxt, nxt], 1), np.stack([ring, sides + ring,
                                                                       sides + nxt], 1)])
    top_positions = np.vstack([top_centre + rim, top_centre])
    top = np.stack([np.full(sides, sides), nxt, ring], 1) + 2 * sides
    positions = np.vstack([side_positions, top_positions])
    normals = np.vstack([side_normals, np.tile([0.0, 1.0, 0.0], (sides + 1, 1))])
    speckle = 0.9 + 0.1 * np.cos(7 * np.arange(len(positions)))
    colours = np.array([0.55, 0.60, 0.64]) * speckle[:, None]
    return Mesh(positions, normals, colours, np.vstack([side, top]).astype(np.int32))


def rest_on_floor(mesh: Mesh) -> Mesh:
    """``mesh`` cut off at the gravel (y = 0): points below it are lifted onto it (keeping
    their normals, so the shading does not change) and triangles lying wholly on it dropped.
    What sinks into the gravel must not show below the floor from a camera at its level."""
    positions = mesh.positions.copy()
    positions[:, 1] = np.maximum(positions[:, 1], 0.0)
    keep = (positions[mesh.triangles, 1] > 0).any(axis=1)
    return Mesh(positions, mesh.normals, mesh.colours, mesh.triangles[keep])


def scenery_mesh(layout: SceneryLayout) -> Mesh:
    """Rocks, driftwood and the air stone as one mesh (the static, opaque scenery)."""
    return rest_on_floor(merge([*(rock_mesh(r) for r in layout.rocks),
                                driftwood_mesh(layout.driftwood),
                                air_stone_mesh(layout.air_stone)]))


def leaf_template(segments: int = LEAF_SEGMENTS) -> np.ndarray:
    """(2 * (segments + 1), 2) float32 ribbon vertices (along 0..1 base to tip, across -1 or
    +1), in triangle-strip order; the leaf narrows to a point at the tip."""
    along = np.repeat(np.linspace(0.0, 1.0, segments + 1), 2)
    across = np.tile([-1.0, 1.0], segments + 1)
    return np.stack([along, across], 1).astype(np.float32)

"""The room round the tank: walls, floor and ceiling, the stand the tank sits on and the black
frame round its glass. Pure numpy; the light is baked into the vertex colours.

The room is static and outside the water, so nothing about it depends on the camera: its
colours are lit once here (a soft ambient, darker towards the floor, and the glow the
aquarium's lamp throws on the wall behind it), and ``shaders/room.vert`` only projects.
Positions in metres in the tank's frame (DESIGN.md): the tank's floor is at y = 0, its back
glass at z = tank.lower[2].
"""

from __future__ import annotations

import numpy as np

from aquarium.render.scenery.meshes import Mesh, merge
from aquarium.render.tank_pass import grid
from aquarium.tank import Tank

STAND_HEIGHT_M = 0.78  # the room's floor lies this far below the stand's top
FRAME_M = 0.012  # the black frame: its width round the glass and its height at the top
BASE_FRAME_M = 0.03  # ... and its height under the tank's floor
STAND_OVERHANG_M = 0.035
WALL_GAP_M = 0.30  # from the back glass to the wall
ROOM_HALF_WIDTH_M = 2.6
ROOM_FRONT_M = 3.6  # from the tank's centre to the wall behind the viewer
CEILING_M = 1.9  # above the tank's floor
# The light varies per vertex: finely enough on the wall behind the tank for the lamp's glow
# (LAMP_SIGMA_M), coarsely elsewhere, where it changes little (the room's triangles are paid
# for every frame the camera moves, docs/GL-NOTES.md).
CELLS_PER_METRE = 5.0
COARSE_CELLS_PER_METRE = 1.5

WALL_ALBEDO = np.array([0.62, 0.58, 0.52])  # warm off-white plaster
FLOOR_ALBEDO = np.array([0.36, 0.25, 0.17])  # oiled oak
CEILING_ALBEDO = np.array([0.70, 0.69, 0.66])
STAND_ALBEDO = np.array([0.13, 0.09, 0.065])  # dark walnut
FRAME_ALBEDO = np.array([0.025, 0.025, 0.028])  # black plastic
AMBIENT = 0.42
LAMP_COLOUR = np.array([0.55, 0.80, 0.82])  # light from the tank's lamp, through the water
LAMP_SIGMA_M = 0.75  # the glow's radius on the wall
SIDE_LIGHT = np.array([-0.45, 0.75, 0.5])  # a window up and to the left of the viewer


def room_light(positions: np.ndarray, normals: np.ndarray, tank: Tank) -> np.ndarray:
    """(V, 3) light falling on room points ``positions`` (V, 3) facing ``normals`` (V, 3):
    ambient, darker near the floor; a window's diffuse light; the lamp's glow round a point
    above the tank."""
    height = np.clip((positions[:, 1] + STAND_HEIGHT_M) / (CEILING_M + STAND_HEIGHT_M), 0, 1)
    ambient = AMBIENT * (0.65 + 0.35 * height)
    window = SIDE_LIGHT / np.linalg.norm(SIDE_LIGHT)
    diffuse = 0.38 * np.clip(normals @ window, 0, None)
    lamp = np.array([0.0, tank.height + 0.12, tank.lower[2]])
    d = positions - lamp
    towards = np.clip(-np.einsum("ij,ij->i", normals, d) / np.linalg.norm(d, axis=1), 0, 1)
    glow = 0.85 * np.exp(-np.einsum("ij,ij->i", d, d) / LAMP_SIGMA_M**2) * (0.3 + 0.7 * towards)
    return (ambient + diffuse)[:, None] * np.ones(3) + glow[:, None] * LAMP_COLOUR


def _quads(parts, albedo: np.ndarray, tank: Tank,
           cells_per_metre: float = CELLS_PER_METRE) -> Mesh:
    """Parallelograms (origin, edge_a, edge_b) gridded and lit; faces towards edge_a x edge_b."""
    positions, normals = [], []
    for origin, edge_a, edge_b in parts:
        cells = tuple(max(1, int(np.ceil(np.linalg.norm(e) * cells_per_metre)))
                      for e in (edge_a, edge_b))
        points = grid(np.asarray(origin, dtype=np.float64), np.asarray(edge_a, dtype=np.float64),
                      np.asarray(edge_b, dtype=np.float64), cells)
        normal = np.cross(edge_a, edge_b)
        positions.append(points)
        normals.append(np.tile(normal / np.linalg.norm(normal), (len(points), 1)))
    p, n = np.vstack(positions), np.vstack(normals)
    colours = np.clip(albedo * room_light(p, n, tank), 0, 1)
    return Mesh(p, n, colours, np.arange(len(p)).reshape(-1, 3))


def box_faces(lower, upper, inward: bool = False) -> list:
    """The six faces of a box as (origin, edge_a, edge_b), facing out (or ``inward``)."""
    (x0, y0, z0), (x1, y1, z1) = lower, upper
    ex, ey, ez = np.eye(3)
    w, h, d = x1 - x0, y1 - y0, z1 - z0
    faces = [
        ((x0, y0, z1), w * ex, h * ey),  # front, +z
        ((x1, y0, z0), -w * ex, h * ey),  # back, -z
        ((x0, y0, z0), d * ez, h * ey),  # left, -x
        ((x1, y0, z1), -d * ez, h * ey),  # right, +x
        ((x0, y1, z1), w * ex, -d * ez),  # top, +y
        ((x0, y0, z0), w * ex, d * ez),  # bottom, -y
    ]
    if inward:
        faces = [(np.asarray(o) + a, -a, b) for o, a, b in faces]
    return faces


def room_mesh(tank: Tank) -> Mesh:
    """The room, the stand and the tank's frame as one mesh with lit colours."""
    (x0, _, z0), (x1, h, z1) = tank.lower, tank.upper
    floor_y = -BASE_FRAME_M - STAND_HEIGHT_M
    room = box_faces((-ROOM_HALF_WIDTH_M, floor_y, z0 - WALL_GAP_M),
                     (ROOM_HALF_WIDTH_M, CEILING_M, ROOM_FRONT_M), inward=True)
    behind_viewer, behind_tank, left, right = room[:4]
    o = STAND_OVERHANG_M
    stand = box_faces((x0 - o, floor_y, z0 - o), (x1 + o, -BASE_FRAME_M, z1 + o))[:5]
    f = FRAME_M
    base = box_faces((x0 - f, -BASE_FRAME_M, z0 - f), (x1 + f, -0.001, z1 + f))[:4]
    # The top frame: four bars round the rim, outside the glass.
    bars = [((x0 - f, h, z1), (x1 + f, h + f, z1 + f)), ((x0 - f, h, z0 - f), (x1 + f, h + f, z0)),
            ((x0 - f, h, z0), (x0, h + f, z1)), ((x1, h, z0), (x1 + f, h + f, z1))]
    top = [face for lo, hi in bars for face in box_faces(lo, hi)[:5]]
    coarse = COARSE_CELLS_PER_METRE
    return merge([
        _quads([behind_tank], WALL_ALBEDO, tank),
        _quads([behind_viewer, left, right], WALL_ALBEDO, tank, coarse),
        _quads([room[5]], FLOOR_ALBEDO, tank, coarse),
        _quads([room[4]], CEILING_ALBEDO, tank, coarse),
        _quads(stand, STAND_ALBEDO, tank),
        _quads(base + top, FRAME_ALBEDO, tank),
    ])

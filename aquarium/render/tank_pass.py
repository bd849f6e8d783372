"""The tank: gravel floor, painted back and side walls, glass edges and the water surface.

The walls are the box's inner faces, wound counter-clockwise seen from inside the tank, so
with back-face culling the walls between the camera and the water disappear by themselves
from any orbit angle, and the far walls remain as the background.
"""

from __future__ import annotations

import moderngl
import numpy as np

from aquarium.render import attributes as attr
from aquarium.render.context import translucent_writes
from aquarium.render.shaders import create_program
from aquarium.render.textures import gravel_texture
from aquarium.render.uniforms import FRAME
from aquarium.tank import Tank

SURFACE_FLOOR, SURFACE_WALL, SURFACE_WATER = 0, 1, 2
GRAVEL_TILE_M = 0.30  # metres of floor covered by one repeat of the gravel texture
GLASS_EDGE_COLOUR = (0.55, 0.78, 0.76, 1.0)  # glass seen edge-on is green
RIM_COLOUR = (0.03, 0.03, 0.03, 1.0)


def quad(corners: np.ndarray) -> np.ndarray:
    """Two triangles (6, 3) from four corners (4, 3) given counter-clockwise."""
    return corners[[0, 1, 2, 0, 2, 3]]


def tank_surfaces(tank: Tank) -> dict[int, np.ndarray]:
    """Triangles of each surface kind: {kind: (T*3, 6) float32 rows of position, normal}.

    Floor and walls face into the tank; the water surface faces up and is drawn from both
    sides.
    """
    (x0, y0, z0), (x1, y1, z1) = tank.lower, tank.upper
    faces = {
        SURFACE_FLOOR: [([[x0, y0, z1], [x1, y0, z1], [x1, y0, z0], [x0, y0, z0]], [0, 1, 0])],
        SURFACE_WALL: [
            ([[x0, y0, z0], [x1, y0, z0], [x1, y1, z0], [x0, y1, z0]], [0, 0, 1]),  # back
            ([[x1, y0, z1], [x0, y0, z1], [x0, y1, z1], [x1, y1, z1]], [0, 0, -1]),  # front
            ([[x0, y0, z1], [x0, y0, z0], [x0, y1, z0], [x0, y1, z1]], [1, 0, 0]),  # left
            ([[x1, y0, z0], [x1, y0, z1], [x1, y1, z1], [x1, y1, z0]], [-1, 0, 0]),  # right
        ],
        SURFACE_WATER: [([[x0, y1, z1], [x1, y1, z1], [x1, y1, z0], [x0, y1, z0]], [0, 1, 0])],
    }
    out = {}
    for kind, quads in faces.items():
        rows = []
        for corners, normal in quads:
            positions = quad(np.asarray(corners, dtype=np.float64))
            rows.append(np.hstack([positions, np.tile(normal, (6, 1))]))
        out[kind] = np.vstack(rows).astype(np.float32)
    return out


def box_edges(lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    """The 12 edges of an axis-aligned box as line segments (24, 3) float32."""
    corners = np.array(
        [[x, y, z] for x in (lower[0], upper[0]) for y in (lower[1], upper[1])
         for z in (lower[2], upper[2])]
    )
    pairs = [(a, b) for a in range(8) for b in range(a + 1, 8)
             if np.count_nonzero(corners[a] != corners[b]) == 1]
    return corners[np.array(pairs).ravel()].astype(np.float32)


class TankPass:
    """GPU resources and draw calls for the tank.

    ``draw_opaque`` draws floor, walls and glass edges; ``draw_water_surface`` the translucent
    surface, after the fish so that it tints them.
    """

    def __init__(self, ctx: moderngl.Context, tank: Tank, seed: int = 0):
        self.ctx = ctx
        self.tank = tank
        self.program = create_program(
            ctx, "tank.vert", "tank.frag", attributes=(attr.POSITION, attr.NORMAL)
        )
        self.lines = create_program(ctx, "line.vert", "line.frag", attributes=(attr.POSITION,))
        FRAME.bind(self.program)
        FRAME.bind(self.lines)

        surfaces = tank_surfaces(tank)
        self._buffers = []
        self._vaos = {}
        for kind, rows in surfaces.items():
            buffer = ctx.buffer(rows.tobytes())
            self._buffers.append(buffer)
            self._vaos[kind] = ctx.vertex_array(
                self.program, [(buffer, "3f 3f", attr.POSITION, attr.NORMAL)]
            )
        edges = box_edges(tank.lower, tank.upper)
        self._edge_buffer = ctx.buffer(edges.tobytes())
        self._edges = ctx.vertex_array(self.lines, [(self._edge_buffer, "3f", attr.POSITION)])

        pixels = gravel_texture(seed=seed)
        self.gravel = ctx.texture(pixels.shape[1::-1], 3, pixels.tobytes())
        self.gravel.build_mipmaps()
        self.gravel.repeat_x = self.gravel.repeat_y = True
        self.gravel.filter = (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR)
        self.program["u_gravel"] = 0
        self.program["u_gravel_tile"] = GRAVEL_TILE_M

    def draw_opaque(self) -> None:
        """Floor, walls (culled where they face away) and the glass edges."""
        self.ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        self.gravel.use(0)
        self.program["u_surface"] = SURFACE_FLOOR
        self._vaos[SURFACE_FLOOR].render(moderngl.TRIANGLES)
        self.program["u_surface"] = SURFACE_WALL
        self._vaos[SURFACE_WALL].render(moderngl.TRIANGLES)
        self.lines["u_colour"] = GLASS_EDGE_COLOUR
        self.lines["u_through_water"] = False
        self.lines["u_depth_bias"] = 1e-4
        self._edges.render(moderngl.LINES)

    def draw_water_surface(self) -> None:
        """The translucent water surface, seen from above or below (no culling, no depth
        writes, alpha blended)."""
        ctx = self.ctx
        ctx.enable(moderngl.DEPTH_TEST | moderngl.BLEND)
        ctx.disable(moderngl.CULL_FACE)
        ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        self.program["u_surface"] = SURFACE_WATER
        with translucent_writes(ctx.fbo, ids=False):
            self._vaos[SURFACE_WATER].render(moderngl.TRIANGLES)
        ctx.disable(moderngl.BLEND)
        ctx.enable(moderngl.CULL_FACE)

    def release(self) -> None:
        for obj in (*self._vaos.values(), self._edges, *self._buffers, self._edge_buffer,
                    self.gravel, self.program, self.lines):
            obj.release()

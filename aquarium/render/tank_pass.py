"""The tank: gravel floor, painted back and side walls and glass edges; the water (its tint,
its depth fog and the sheen of its surface) is computed per vertex by ``lighting.glsl``.

The walls are the box's inner faces, wound counter-clockwise seen from inside the tank, so
with back-face culling the walls between the camera and the water disappear by themselves
from any orbit angle, and the far walls remain as the background.
"""

from __future__ import annotations

import moderngl
import numpy as np

from aquarium.render import attributes as attr
from aquarium.render.shaders import create_program
from aquarium.render.textures import gravel_texture
from aquarium.render.uniforms import FRAME
from aquarium.render.water.caustics import CausticsTexture
from aquarium.tank import Tank

SURFACE_FLOOR, SURFACE_WALL = 0, 1
GRAVEL_TILE_M = 0.30  # metres of floor covered by one repeat of the gravel texture
GLASS_EDGE_COLOUR = (0.55, 0.78, 0.76, 1.0)  # glass seen edge-on is green
RIM_COLOUR = (0.03, 0.03, 0.03, 1.0)


def grid(origin: np.ndarray, edge_a: np.ndarray, edge_b: np.ndarray, cells: tuple[int, int]):
    """Triangles (6 * na * nb, 3) of the parallelogram ``origin + s * edge_a + t * edge_b``
    cut into ``cells`` (na, nb), counter-clockwise seen from the side ``edge_a x edge_b``
    points to."""
    na, nb = cells
    s, t = np.meshgrid(np.linspace(0, 1, na + 1), np.linspace(0, 1, nb + 1), indexing="ij")
    points = origin + s[..., None] * edge_a + t[..., None] * edge_b  # (na+1, nb+1, 3)
    a, b = points[:-1, :-1], points[1:, :-1]
    c, d = points[1:, 1:], points[:-1, 1:]
    return np.stack([a, b, c, a, c, d], axis=2).reshape(-1, 3)


def tank_surfaces(tank: Tank, cells_per_metre: float = 28.0) -> dict[int, np.ndarray]:
    """Triangles of each surface kind: {kind: (T*3, 6) float32 rows of position, normal}.

    Floor and walls face into the tank. They are cut into a grid of about
    ``cells_per_metre`` cells per metre because lighting and water are computed per vertex.
    """
    (x0, y0, z0), (x1, _, z1) = tank.lower, tank.upper
    w, h, d = tank.size
    ex, ey, ez = np.eye(3)

    def cells(*lengths):
        return tuple(max(2, int(np.ceil(n * cells_per_metre))) for n in lengths)

    faces = {
        SURFACE_FLOOR: [(np.array([x0, y0, z1]), w * ex, -d * ez, cells(w, d))],
        SURFACE_WALL: [
            (np.array([x0, y0, z0]), w * ex, h * ey, cells(w, h)),  # back, facing +z
            (np.array([x1, y0, z1]), -w * ex, h * ey, cells(w, h)),  # front, facing -z
            (np.array([x0, y0, z1]), -d * ez, h * ey, cells(d, h)),  # left, facing +x
            (np.array([x1, y0, z0]), d * ez, h * ey, cells(d, h)),  # right, facing -x
        ],
    }
    out = {}
    for kind, parts in faces.items():
        rows = []
        for origin, edge_a, edge_b, n in parts:
            normal = np.cross(edge_a, edge_b)
            normal /= np.linalg.norm(normal)
            positions = grid(origin, edge_a, edge_b, n)
            rows.append(np.hstack([positions, np.tile(normal, (len(positions), 1))]))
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

    ``draw_opaque`` draws floor (with or without caustics), walls and glass edges.
    """

    def __init__(self, ctx: moderngl.Context, tank: Tank, seed: int = 0):
        self.ctx = ctx
        self.tank = tank
        self.program = create_program(
            ctx, "tank.vert", "tank.frag", attributes=(attr.POSITION, attr.NORMAL)
        )
        self.lines = create_program(ctx, "line.vert", "line.frag", attributes=(attr.POSITION,))
        # The floor with caustics is a program of its own, so the bare tank pays nothing for
        # them (on llvmpipe a branch around a texture fetch does not skip it: GL-NOTES).
        self.caustic_program = create_program(
            ctx, "tank.vert", "tank.frag", defines={"CAUSTICS": 1},
            attributes=(attr.POSITION, attr.NORMAL),
        )
        CausticsTexture.bind(self.caustic_program)
        for program in (self.program, self.caustic_program, self.lines):
            FRAME.bind(program)

        surfaces = tank_surfaces(tank)
        self._buffers = []
        self._vaos = {}
        for kind, rows in surfaces.items():
            buffer = ctx.buffer(rows.tobytes())
            self._buffers.append(buffer)
            self._vaos[kind] = ctx.vertex_array(
                self.program, [(buffer, "3f 3f", attr.POSITION, attr.NORMAL)]
            )
            if kind == SURFACE_FLOOR:
                self._caustic_floor = ctx.vertex_array(
                    self.caustic_program, [(buffer, "3f 3f", attr.POSITION, attr.NORMAL)]
                )
        edges = box_edges(tank.lower, tank.upper)
        self._edge_buffer = ctx.buffer(edges.tobytes())
        self._edges = ctx.vertex_array(self.lines, [(self._edge_buffer, "3f", attr.POSITION)])

        pixels = gravel_texture(seed=seed)
        self.gravel = ctx.texture(pixels.shape[1::-1], 3, pixels.tobytes())
        self.gravel.build_mipmaps()
        self.gravel.repeat_x = self.gravel.repeat_y = True
        # One mip level per pixel, as for the fish patterns: with a moving camera (the tank
        # redrawn every frame) trilinear filtering costs ~14 % of the empty tank's frame on
        # llvmpipe, and on gravel the seams between levels do not show.
        self.gravel.filter = (moderngl.LINEAR_MIPMAP_NEAREST, moderngl.LINEAR)
        for program in (self.program, self.caustic_program):
            program["u_gravel"] = 0
            program["u_gravel_tile"] = GRAVEL_TILE_M
        self.caustic_program["u_surface"] = SURFACE_FLOOR
        self.show_glass = True  # draw the glass edges

    def draw_opaque(self, caustics: bool = False) -> None:
        """Floor (with ``caustics``: the caustic texture must be in use), walls (culled where
        they face away) and the glass edges (``show_glass``)."""
        self.draw_floor(caustics)
        self.draw_walls()

    def draw_floor(self, caustics: bool = False) -> None:
        """The gravel floor alone (with ``caustics``: the caustic texture must be in use)."""
        self.ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        self.gravel.use(0)
        if caustics:
            self._caustic_floor.render(moderngl.TRIANGLES)
        else:
            self.program["u_surface"] = SURFACE_FLOOR
            self._vaos[SURFACE_FLOOR].render(moderngl.TRIANGLES)

    def draw_walls(self) -> None:
        """The walls and the glass edges, without the floor."""
        self.ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        self.program["u_surface"] = SURFACE_WALL
        self._vaos[SURFACE_WALL].render(moderngl.TRIANGLES)
        if self.show_glass:
            self.lines["u_colour"] = GLASS_EDGE_COLOUR
            self.lines["u_through_water"] = False
            self.lines["u_depth_bias"] = 1e-4
            self._edges.render(moderngl.LINES)

    def release(self) -> None:
        for obj in (*self._vaos.values(), self._caustic_floor, self._edges, *self._buffers,
                    self._edge_buffer, self.gravel, self.program, self.caustic_program,
                    self.lines):
            obj.release()

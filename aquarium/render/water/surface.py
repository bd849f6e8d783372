"""The water surface seen from below (``shaders/surface.*``): the tank's top as a grid facing
down, so back-face culling hides it from a camera above the water and it costs nothing there."""

from __future__ import annotations

import moderngl
import numpy as np

from aquarium.render import attributes as attr
from aquarium.render.shaders import create_program
from aquarium.render.tank_pass import grid
from aquarium.render.uniforms import FRAME
from aquarium.render.water.caustics import CausticsTexture
from aquarium.tank import Tank

CELLS_PER_METRE = 10.0  # the water fades slowly across it; fewer triangles cost less


def surface_triangles(tank: Tank, cells_per_metre: float = CELLS_PER_METRE) -> np.ndarray:
    """(T * 3, 3) float32 positions of the surface, counter-clockwise seen from below."""
    (x0, _, z0), (x1, y1, z1) = tank.lower, tank.upper
    cells = tuple(max(2, int(np.ceil(n * cells_per_metre))) for n in (x1 - x0, z1 - z0))
    # edge_a x edge_b = +x cross +z = -y: the front side faces down.
    return grid(np.array([x0, y1, z0]), np.array([x1 - x0, 0.0, 0.0]),
                np.array([0.0, 0.0, z1 - z0]), cells).astype(np.float32)


class SurfacePass:
    """Draws the underside of the surface, opaque; the caustic texture must be in use. Nothing
    lies behind it in the water, so it needs no depth writes and may be drawn with the
    translucent passes."""

    def __init__(self, ctx: moderngl.Context, tank: Tank):
        self.ctx = ctx
        self.program = create_program(ctx, "surface.vert", "surface.frag",
                                      attributes=(attr.POSITION,))
        FRAME.bind(self.program)
        CausticsTexture.bind(self.program)
        self.buffer = ctx.buffer(surface_triangles(tank).tobytes())
        self.vao = ctx.vertex_array(self.program, [(self.buffer, "3f", attr.POSITION)])

    def draw(self) -> None:
        self.ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        self.vao.render(moderngl.TRIANGLES)

    def release(self) -> None:
        for obj in (self.vao, self.buffer, self.program):
            obj.release()

"""Markers for the app and for checking the renderer: small cubes (control points, targets)
and trail polylines (where a fish has been)."""

from __future__ import annotations

import moderngl
import numpy as np

from aquarium.render import attributes as attr
from aquarium.render.shaders import create_program
from aquarium.render.uniforms import FRAME


def unit_cube() -> np.ndarray:
    """A cube of edge 1 centred at the origin: (36, 6) float32 rows of position, normal,
    triangles counter-clockwise seen from outside."""
    rows = []
    for axis in range(3):
        for sign in (-1.0, 1.0):
            normal = np.zeros(3)
            normal[axis] = sign
            u, v = np.zeros(3), np.zeros(3)
            u[(axis + 1) % 3], v[(axis + 2) % 3] = 1.0, 1.0
            if sign < 0:
                u, v = v, u  # keep the winding counter-clockwise from outside
            centre = normal * 0.5
            corners = [centre + 0.5 * (a * u + b * v) for a, b in ((-1, -1), (1, -1), (1, 1),
                                                                    (-1, 1))]
            for k in (0, 1, 2, 0, 2, 3):
                rows.append(np.concatenate([corners[k], normal]))
    return np.asarray(rows, dtype=np.float32)


class _GrowingBuffer:
    """A dynamic vertex buffer that reallocates (doubling) only when the data outgrows it."""

    def __init__(self, ctx: moderngl.Context, initial_bytes: int = 4096):
        self.ctx = ctx
        self.buffer = ctx.buffer(reserve=initial_bytes, dynamic=True)
        self.generation = 0  # bumped on reallocation: vertex arrays must be rebuilt

    def write(self, data: bytes) -> None:
        if len(data) > self.buffer.size:
            self.buffer.release()
            self.buffer = self.ctx.buffer(reserve=max(len(data), 2 * self.buffer.size),
                                          dynamic=True)
            self.generation += 1
        self.buffer.write(data)


class MarkerPass:
    """Instanced marker cubes and line strips, drawn on top of the scene's depth."""

    def __init__(self, ctx: moderngl.Context):
        self.ctx = ctx
        self.cubes = create_program(
            ctx,
            "marker.vert",
            "marker.frag",
            attributes=(attr.POSITION, attr.NORMAL, attr.OFFSET, attr.COLOUR),
        )
        self.lines = create_program(ctx, "line.vert", "line.frag", attributes=(attr.POSITION,))
        FRAME.bind(self.cubes)
        FRAME.bind(self.lines)
        self._cube = ctx.buffer(unit_cube().tobytes())
        self._instances = _GrowingBuffer(ctx)
        self._points = _GrowingBuffer(ctx)
        self._cube_vao = self._line_vao = None
        self._cube_generation = self._line_generation = -1

    def draw_cubes(self, centres: np.ndarray, colours: np.ndarray, size: float = 0.01) -> None:
        """Cubes of edge ``size`` (m) at ``centres`` (M, 3) m, coloured ``colours`` (M, 4) or
        (4,) rgba 0..1."""
        centres = np.asarray(centres, dtype=np.float32).reshape(-1, 3)
        if len(centres) == 0:
            return
        colours = np.broadcast_to(np.asarray(colours, dtype=np.float32), (len(centres), 4))
        self._instances.write(np.hstack([centres, colours]).astype(np.float32).tobytes())
        if self._cube_generation != self._instances.generation:
            self._cube_vao = self.ctx.vertex_array(
                self.cubes,
                [
                    (self._cube, "3f 3f", attr.POSITION, attr.NORMAL),
                    (self._instances.buffer, "3f 4f/i", attr.OFFSET, attr.COLOUR),
                ],
            )
            self._cube_generation = self._instances.generation
        self.ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        self.cubes["u_size"] = float(size)
        self._cube_vao.render(moderngl.TRIANGLES, instances=len(centres))

    def draw_polyline(self, points: np.ndarray, colour: tuple[float, float, float, float]) -> None:
        """A line strip through ``points`` (P, 3) m, in ``colour`` rgba 0..1, tinted by water."""
        self._draw_lines(points, colour, moderngl.LINE_STRIP, blend=False)

    def draw_lines(self, segments: np.ndarray, colour: tuple[float, float, float, float]) -> None:
        """Separate line segments (L, 2, 3) m in one draw, ``colour`` rgba 0..1 blended (a
        faint grid), tinted by water."""
        self._draw_lines(segments, colour, moderngl.LINES, blend=True)

    def _draw_lines(self, points: np.ndarray, colour: tuple[float, float, float, float],
                    mode: int, blend: bool) -> None:
        points = np.asarray(points, dtype=np.float32).reshape(-1, 3)
        if len(points) < 2:
            return
        self._points.write(points.tobytes())
        if self._line_generation != self._points.generation:
            self._line_vao = self.ctx.vertex_array(
                self.lines, [(self._points.buffer, "3f", attr.POSITION)]
            )
            self._line_generation = self._points.generation
        self.ctx.enable(moderngl.DEPTH_TEST)
        if blend:
            self.ctx.enable(moderngl.BLEND)
            self.ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        self.lines["u_colour"] = tuple(float(c) for c in colour)
        self.lines["u_through_water"] = True
        self.lines["u_depth_bias"] = 0.0
        self._line_vao.render(mode, vertices=len(points))
        if blend:
            self.ctx.disable(moderngl.BLEND)

    def release(self) -> None:
        for obj in (self._cube_vao, self._line_vao, self._cube, self._instances.buffer,
                    self._points.buffer, self.cubes, self.lines):
            if obj is not None:
                obj.release()

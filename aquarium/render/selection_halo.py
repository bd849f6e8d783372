"""The selected fish's halo: a rim of one colour just outside its body as drawn.

The body is drawn once more, its surface pushed out along the normals by
:data:`HALO_PX` pixels' worth of metres at the fish, with the front faces culled: where the
body itself is in front, the depth test hides the pushed surface, so only a rim around the
silhouette shows. It marks the fish whatever its colours (a colour change does not show on a
white fish) and leaves every pixel of the fish itself as it was. One fish, one instanced draw
at the level of detail the fish pass chose for it. Its pixels carry the fish's ID, so a
click on the rim picks the fish it surrounds.
"""

from __future__ import annotations

import moderngl
import numpy as np

from aquarium.render import attributes as attr
from aquarium.render.cameras import Camera
from aquarium.render.fish_geometry import BODY_FORMAT
from aquarium.render.fish_pass import FRAMES_UNIT, FishPass, cut_at_glass, instance_format
from aquarium.render.shaders import create_program
from aquarium.render.uniforms import FRAME

# The body's vertex attributes but its uv (the halo has no pattern), whose bytes are skipped.
_HALO_VERTEX = attr.BODY_VERTEX[:-1]
_HALO_FORMAT = BODY_FORMAT.removesuffix("2f") + "8x"
assert attr.BODY_VERTEX[-1] == attr.FISH_UV and BODY_FORMAT.endswith(" 2f")

#: The rim's width on screen, pixels.
HALO_PX = 2.0
#: Its colour: the window's colour for the selected fish's current target.
HALO_COLOUR = (1.0, 0.85, 0.2, 1.0)


class SelectionHalo:
    """Draws the halo of one fish of a :class:`FishPass`, after its bodies."""

    def __init__(self, ctx: moderngl.Context, fish: FishPass):
        self.ctx = ctx
        self.fish = fish
        self.program = create_program(
            ctx, "fish_body.vert", "fish.frag", defines={"SELECTION_HALO": 1},
            attributes=(*_HALO_VERTEX, attr.FISH_INSTANCE),
        )
        FRAME.bind(self.program)
        self.program["u_frames"] = FRAMES_UNIT
        self.program["u_halo_colour"] = HALO_COLOUR
        fmt, names = instance_format(self.program)
        self._row = ctx.buffer(reserve=fish.instance_row_bytes, dynamic=True)
        self._vaos = [
            ctx.vertex_array(
                self.program,
                [(level.body_vertices, _HALO_FORMAT, *_HALO_VERTEX), (self._row, fmt, *names)],
                index_buffer=level.body, index_element_size=4,
            )
            for level in fish.levels
        ]
        self._level = -1

    def prepare(self, camera: Camera, index: int | None, poses: np.ndarray | None) -> None:
        """Choose the fish to surround: row ``index`` of ``poses`` (K, 9) radians, the fish
        pass's last prepared fish (None: no halo; so is a fish it did not draw); call after
        the fish pass's prepare."""
        levels = self.fish.chosen_levels
        if index is None or not 0 <= index < len(levels) or levels[index] < 0:
            self._level = -1
            return
        self._level = int(levels[index])
        self._row.write(self.fish.instance_row(index))
        centre = np.asarray(poses[index, :3], dtype=np.float64)
        self.program["u_halo_m"] = float(HALO_PX / camera.pixels_per_metre(centre))

    def draw(self) -> None:
        """Draw the prepared halo (nothing without one) with depth test and writes, into the
        target in use; the frame block must be bound."""
        if self._level < 0:
            return
        ctx = self.ctx
        self.fish.frames.use(FRAMES_UNIT)
        ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        ctx.cull_face = "front"
        try:
            with cut_at_glass(ctx):  # as the body it surrounds
                self._vaos[self._level].render(moderngl.TRIANGLES)
        finally:
            ctx.cull_face = "back"

    def release(self) -> None:
        for vao in self._vaos:
            vao.release()
        self._row.release()
        self.program.release()

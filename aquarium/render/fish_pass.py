"""The fish on the GPU: N deforming NURBS bodies, instanced, one draw per level of detail.

Per frame the only uploads are the ring frames of all fish (one RGBA32F texture, a row per
fish, 3 texels a ring: 54 where the control net has 144 points) and, per level, the instance
rows of the fish drawn at that level (index and looks); the vertex shaders evaluate the
surface exactly from constant per-vertex factors (:mod:`aquarium.render.fish_geometry`).
Bodies are drawn first, opaque, nearest first; fins after them, single plates without
culling, blended and without depth writes, farthest first, so a fin never hides the body
behind it and fins read as translucent.
"""

from __future__ import annotations

import contextlib
import time
from collections.abc import Iterator
from dataclasses import dataclass

import moderngl
import numpy as np

from aquarium.body import FishModel
from aquarium.pose import POSITION
from aquarium.render import attributes as attr
from aquarium.render.appearance import FishAppearance
from aquarium.render.cameras import Camera
from aquarium.render.context import translucent_writes
from aquarium.render.fish_geometry import BODY_FORMAT, FIN_FORMAT, level_geometry
from aquarium.render.lod import (
    ERROR_POSES,
    OUTLINE_TOLERANCE_PX,
    RENDER_LEVELS,
    VERTEX_LIT_FROM,
    bin_by_level,
    choose_levels,
    relative_outline_errors,
)
from aquarium.render.shaders import create_program
from aquarium.render.uniforms import FRAME
from aquarium.render.water.caustics import CausticsTexture

FRAMES_UNIT, PATTERNS_UNIT = 1, 3
# Per-instance rows: the fish index (its int32 bits) and its looks, attributes.INSTANCE order.
INSTANCE_FORMATS = ("1i", "4f", "4f", "3f")
INSTANCE_WIDTH = 12  # float32 columns of an instance row
# A bent fish stays inside the sphere around G that holds the straight fish, since bending
# only folds the body towards G; the margin covers the fins' flapping.
BOUND_MARGIN = 1.15
# The wet sheen of fish up close: specular * gain + floor (at most 1), shininess * tightening.
SHEEN_GAIN, SHEEN_FLOOR, SHEEN_TIGHTENING = 1.5, 0.25, 1.8


# The fish shaders cut the fish at the tank's four walls and floor with this many clip
# distances (fish_vertex.glsl); GL_CLIP_DISTANCE0 is the first one's enable.
GLASS_CLIP_PLANES = 5
_GL_CLIP_DISTANCE0 = 0x3000


@contextlib.contextmanager
def cut_at_glass(ctx: moderngl.Context) -> Iterator[None]:
    """Fish programs drawn inside are cut at the glass and the floor (the clip distances
    fish_vertex.glsl writes; enabled only here, as a program that writes none leaves enabled
    ones undefined)."""
    for plane in range(GLASS_CLIP_PLANES):
        ctx.enable_direct(_GL_CLIP_DISTANCE0 + plane)
    try:
        yield
    finally:
        for plane in range(GLASS_CLIP_PLANES):
            ctx.disable_direct(_GL_CLIP_DISTANCE0 + plane)


def instance_format(program: moderngl.Program) -> tuple[str, list[str]]:
    """The per-instance buffer format for ``program`` and the attribute names it binds: the
    linker drops inputs a program does not use, and their bytes are skipped."""
    parts, names = [], []
    for name, fmt in zip(attr.INSTANCE, INSTANCE_FORMATS, strict=True):
        if name in program:
            parts.append(fmt)
            names.append(name)
        else:
            parts.append(f"{4 * int(fmt[0])}x")
    return " ".join(parts) + "/i", names


@dataclass
class _Level:
    """GPU data of one level: body and fin vertices and triangles, their instance lists."""

    body_vertices: moderngl.Buffer
    body: moderngl.Buffer
    fin_vertices: moderngl.Buffer
    fins: moderngl.Buffer
    body_triangles: int
    fin_triangles: int
    body_instances: moderngl.Buffer | None = None
    fin_instances: moderngl.Buffer | None = None
    body_vao: moderngl.VertexArray | None = None
    fins_vao: moderngl.VertexArray | None = None
    detail_fins_vao: moderngl.VertexArray | None = None  # rayed fins with soft edges

    def vertex_arrays(self) -> tuple:
        return (self.body_vao, self.fins_vao, self.detail_fins_vao)

    def resources(self) -> tuple:
        return (*self.vertex_arrays(), self.body_instances, self.fin_instances,
                self.body_vertices, self.body, self.fin_vertices, self.fins)


class FishPass:
    """Draws K fish of one :class:`FishModel` with per-fish looks.

    Parameters
    ----------
    ctx : the GL context.
    model : the body model (it builds the meshes).
    outline_tolerance_px : the level-of-detail tolerance (see :mod:`aquarium.render.lod`).
    levels : (along, around) of the levels of detail, finest first.
    vertex_lit_from : the first level whose bodies are lit per vertex (none: len(levels)).
    """

    def __init__(
        self,
        ctx: moderngl.Context,
        model: FishModel,
        outline_tolerance_px: float = OUTLINE_TOLERANCE_PX,
        levels: tuple[tuple[int, int], ...] = RENDER_LEVELS,
        vertex_lit_from: int = VERTEX_LIT_FROM,
    ):
        self.ctx = ctx
        self.model = model
        self.meshes = [model.mesh_for(along, around) for along, around in levels]
        self.outline_tolerance_px = outline_tolerance_px
        body_attributes = (*attr.BODY_VERTEX, attr.FISH_INSTANCE, attr.FISH_MATERIAL,
                           attr.FISH_TINT)
        self.body_program = create_program(
            ctx, "fish_body.vert", "fish.frag", attributes=body_attributes,
        )
        self.body_lit_program = create_program(
            ctx, "fish_body.vert", "fish.frag", defines={"VERTEX_LIT": 1},
            attributes=body_attributes,
        )
        fin_attributes = (*attr.FIN_VERTEX, attr.FISH_INSTANCE, attr.FISH_FIN_COLOUR,
                          attr.FISH_TINT)
        self.fin_program = create_program(
            ctx, "fish_fin.vert", "fish.frag", defines={"FINS": 1}, attributes=fin_attributes,
        )
        # Fish up close (SceneFeatures.fish_detail): fins with rays and soft edges, their own
        # program so that plain fins keep their cost.
        self.detail_fin_program = create_program(
            ctx, "fish_fin.vert", "fish.frag", defines={"FINS": 1, "FIN_DETAIL": 1},
            attributes=fin_attributes,
        )
        self.detail = False
        for program in (self.body_program, self.body_lit_program, self.fin_program,
                        self.detail_fin_program):
            FRAME.bind(program)
            CausticsTexture.bind(program)
            program["u_frames"] = FRAMES_UNIT
        for program in (self.body_program, self.body_lit_program):
            program["u_patterns"] = PATTERNS_UNIT
        self.vertex_lit_from = vertex_lit_from

        self.levels: list[_Level] = []
        for mesh in self.meshes:
            geometry = level_geometry(mesh, model.net)
            self.levels.append(_Level(
                body_vertices=ctx.buffer(geometry.body_rows.tobytes()),
                body=ctx.buffer(geometry.body_triangles.tobytes()),
                fin_vertices=ctx.buffer(geometry.fin_rows.tobytes()),
                fins=ctx.buffer(geometry.fin_triangles.tobytes()),
                body_triangles=len(geometry.body_triangles),
                fin_triangles=len(geometry.fin_triangles),
            ))

        length = model.shape.length
        error_nets = model.control_nets(ERROR_POSES)
        self.relative_errors = relative_outline_errors(self.meshes, model.net, error_nets, length)
        finest = self.meshes[0].positions(error_nets[0])
        self.relative_radius = BOUND_MARGIN * np.linalg.norm(finest, axis=1).max() / length

        self.capacity = 0
        self.frames: moderngl.Texture | None = None
        self._frame_map = model.net.frame_map.astype(np.float32)  # (frame rows, basis)
        self.frame_rows = len(self._frame_map)
        self._staging = np.zeros((0, self.frame_rows, 4), dtype=np.float32)
        self._basis = np.zeros((0, self._frame_map.shape[1], 4), dtype=np.float32)
        self.patterns: moderngl.TextureArray | None = None
        self.appearance: FishAppearance | None = None
        self._looks = np.zeros((0, INSTANCE_WIDTH), dtype=np.float32)
        self.present_rows = np.zeros(0, dtype=np.int32)  # fish of the last prepare, not absent
        self.chosen_levels = np.zeros(0, dtype=np.int64)  # (K,) of the last prepare, -1 unseen
        self.triangles_drawn = 0
        self.fish_per_level = np.zeros(len(self.levels), dtype=np.int64)
        self.prepare_seconds = 0.0

    # -- resources ------------------------------------------------------------------------

    def _ensure_capacity(self, n_fish: int) -> None:
        """Grow the ring-frame texture and instance buffers (doubling) to hold ``n_fish``."""
        if n_fish <= self.capacity:
            return
        capacity = max(16, 1 << int(np.ceil(np.log2(n_fish))))
        if self.frames is not None:
            self.frames.release()
        # RGBA, not RGB: llvmpipe fetches 16-byte texels faster than 12-byte ones (measured
        # ~10 % of the frame with 100 fish); the fourth channel is unused.
        self.frames = self.ctx.texture((self.frame_rows, capacity), 4, dtype="f4")
        self.frames.filter = (moderngl.NEAREST, moderngl.NEAREST)
        fin_instance = instance_format(self.fin_program)
        row_bytes = 4 * INSTANCE_WIDTH
        for index, level in enumerate(self.levels):
            body_program = (self.body_lit_program if index >= self.vertex_lit_from
                            else self.body_program)
            body_instance = instance_format(body_program)
            for obj in (*level.vertex_arrays(), level.body_instances, level.fin_instances):
                if obj is not None:
                    obj.release()
            level.body_instances = self.ctx.buffer(reserve=row_bytes * capacity, dynamic=True)
            level.fin_instances = self.ctx.buffer(reserve=row_bytes * capacity, dynamic=True)
            level.body_vao = self.ctx.vertex_array(
                body_program,
                [(level.body_vertices, BODY_FORMAT, *attr.BODY_VERTEX),
                 (level.body_instances, body_instance[0], *body_instance[1])],
                index_buffer=level.body, index_element_size=4,
            )
            level.fins_vao, level.detail_fins_vao = (self.ctx.vertex_array(
                program,
                [(level.fin_vertices, FIN_FORMAT, *attr.FIN_VERTEX),
                 (level.fin_instances, fin_instance[0], *fin_instance[1])],
                index_buffer=level.fins, index_element_size=4,
            ) for program in (self.fin_program, self.detail_fin_program))
        self.capacity = capacity

    def set_appearance(self, appearance: FishAppearance) -> None:
        """Upload the looks of ``appearance.n_fish`` fish (not per frame). Patterns already
        uploaded (the same array, as :meth:`FishAppearance.take` shares it) are kept, so a
        change of fish count or a highlight only rewrites the per-fish rows."""
        self._ensure_capacity(appearance.n_fish)
        same_patterns = (self.appearance is not None
                         and appearance.patterns is self.appearance.patterns)
        self.appearance = appearance
        if not same_patterns:
            self._upload_patterns(appearance.patterns)
        # One instance row per fish; a frame's instance lists are rows of it, in draw order.
        info = appearance.info_rows()  # (K, 3, 4)
        looks = np.zeros((appearance.n_fish, INSTANCE_WIDTH), dtype=np.float32)
        looks[:, 0] = np.arange(appearance.n_fish, dtype=np.int32).view(np.float32)
        looks[:, 1:5] = info[:, 0]
        looks[:, 5:9] = info[:, 1]
        looks[:, 9:12] = info[:, 2, :3]
        self._looks = looks
        self._apply_sheen()

    @property
    def instance_row_bytes(self) -> int:
        """The bytes of one fish's instance row."""
        return 4 * INSTANCE_WIDTH

    def instance_row(self, index: int) -> np.ndarray:
        """(INSTANCE_WIDTH,) float32: fish ``index``'s instance row (its looks)."""
        return self._looks[index]

    def set_detail(self, detail: bool) -> None:
        """Fish up close on or off: rayed, soft-edged fins and a wet sheen."""
        if detail != self.detail:
            self.detail = detail
            self._apply_sheen()

    def _apply_sheen(self) -> None:
        """Wet skin: with detail, a stronger and tighter highlight than the variety's own."""
        if self.appearance is None:
            return
        material = self.appearance.info_rows()[:, 0]
        if self.detail:
            self._looks[:, 3] = np.minimum(material[:, 2] * SHEEN_GAIN + SHEEN_FLOOR, 1.0)
            self._looks[:, 4] = material[:, 3] * SHEEN_TIGHTENING
        else:
            self._looks[:, 3:5] = material[:, 2:4]

    def _upload_patterns(self, patterns: np.ndarray) -> None:
        """The skin patterns (P, H, W, 3) uint8 as a mipmapped texture array."""
        if self.patterns is not None:
            self.patterns.release()
        p, h, w, _ = patterns.shape
        self.patterns = self.ctx.texture_array((w, h, p), 3, np.ascontiguousarray(patterns))
        self.patterns.repeat_x = False  # along u: snout to tail, no wrap
        self.patterns.repeat_y = True  # around v: the seam v = 0 = 1 wraps
        self.patterns.build_mipmaps()
        # One mip level per pixel, not a blend of two: on llvmpipe trilinear filtering costs
        # 12 % of the frame with 100 fish, and the patterns are soft enough that the seams
        # between levels do not show.
        self.patterns.filter = (moderngl.LINEAR_MIPMAP_NEAREST, moderngl.LINEAR)

    # -- per frame ------------------------------------------------------------------------

    def choose_levels(self, camera: Camera, centres: np.ndarray, lengths: np.ndarray) -> np.ndarray:
        """(K,) int level of each fish for ``camera``, -1 where its bounding sphere is outside
        the view. ``centres`` (K, 3) are the fish's G (m), ``lengths`` (K,) m."""
        radii = self.relative_radius * lengths
        visible = camera.spheres_visible(centres, radii)
        screen_lengths = lengths * camera.pixels_per_metre(centres)
        levels = choose_levels(screen_lengths, self.relative_errors, self.outline_tolerance_px)
        return np.where(visible, levels, -1)

    def draw(self, camera: Camera, poses: np.ndarray, lengths: np.ndarray) -> None:
        """Draw fish ``poses`` (K, 9) radians of ``lengths`` (K,) m: :meth:`prepare`, then
        :meth:`draw_bodies` and :meth:`draw_fins`."""
        self.prepare(camera, poses, lengths)
        self.draw_bodies()
        self.draw_fins()

    def prepare(self, camera: Camera, poses: np.ndarray, lengths: np.ndarray) -> None:
        """Choose levels and upload the frames and instance lists of fish ``poses`` (K, 9)
        radians of ``lengths`` (K,) m for ``camera``; K may not exceed the appearance's fish
        count, and fish whose pose holds NaN (absent from a recording's frame) are not drawn.
        Drawing follows with :meth:`draw_bodies` and :meth:`draw_fins`. ``prepare_seconds``
        keeps the time it took (CPU and upload submission)."""
        started = time.perf_counter()
        try:
            self._prepare(camera, poses, lengths)
        finally:
            self.prepare_seconds = time.perf_counter() - started

    def _prepare(self, camera: Camera, poses: np.ndarray, lengths: np.ndarray) -> None:
        poses = np.asarray(poses, dtype=np.float64).reshape(-1, 9)
        lengths = np.asarray(lengths, dtype=np.float64).reshape(-1)
        k = len(poses)
        self.triangles_drawn = 0
        self.fish_per_level[:] = 0
        self.present_rows = np.zeros(0, dtype=np.int32)
        self.chosen_levels = np.full(k, -1, dtype=np.int64)
        if k == 0:
            return
        if self.appearance is None or k > self.appearance.n_fish:
            raise ValueError(f"{k} fish to draw but looks set for "
                             f"{0 if self.appearance is None else self.appearance.n_fish}")
        self._ensure_capacity(k)
        absent = np.isnan(poses).any(axis=1)  # fish not in this frame of a recording
        if absent.any():
            poses = np.where(absent[:, None], 0.0, poses)
        centres = poses[:, POSITION]
        levels = np.where(absent, -1, self.choose_levels(camera, centres, lengths))
        self.chosen_levels = levels
        # Nearest first within a level: opaque bodies then hide what lies behind them before
        # it is shaded (early depth test); the blended fins go the other way, farthest first.
        order, starts = bin_by_level(levels, len(self.levels), camera.view_depth(centres))
        if len(order) == 0:
            return
        self._upload_frames(poses, lengths)
        self.present_rows = np.flatnonzero(~absent).astype(np.int32)
        counts = np.diff(starts)
        self.fish_per_level[:] = counts
        rows = self._looks[order]
        for level, start, count in zip(self.levels, starts, counts, strict=False):
            if count:
                chosen = rows[start : start + count]
                level.body_instances.write(chosen)  # contiguous rows: no bytes copy
                level.fin_instances.write(np.ascontiguousarray(chosen[::-1]))
                self.triangles_drawn += int(count) * (level.body_triangles + level.fin_triangles)

    def draw_bodies(self) -> None:
        """Draw the prepared fish's bodies, opaque. The frame block must be bound and the
        target in use."""
        if not self.fish_per_level.any():
            return
        self.frames.use(FRAMES_UNIT)
        self.patterns.use(PATTERNS_UNIT)
        self.ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        with cut_at_glass(self.ctx):
            for level, count in zip(self.levels, self.fish_per_level, strict=True):
                if count and level.body_triangles:
                    level.body_vao.render(moderngl.TRIANGLES, instances=int(count))

    def draw_fins(self) -> None:
        """Draw the prepared fish's fins, after everything opaque: one plate seen from either
        side, so no culling; translucent, so blended and without depth writes, coarse levels
        (far fish) first."""
        if not self.fish_per_level.any():
            return
        ctx = self.ctx
        self.frames.use(FRAMES_UNIT)
        ctx.enable(moderngl.DEPTH_TEST)
        ctx.disable(moderngl.CULL_FACE)
        ctx.enable(moderngl.BLEND)
        ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        # A fin's ID marks the fish it belongs to.
        with translucent_writes(ctx.fbo, ids=True), cut_at_glass(ctx):
            for level, count in reversed(list(zip(self.levels, self.fish_per_level,
                                                  strict=True))):
                if count and level.fin_triangles:
                    vao = level.detail_fins_vao if self.detail else level.fins_vao
                    vao.render(moderngl.TRIANGLES, instances=int(count))
        ctx.disable(moderngl.BLEND)
        ctx.enable(moderngl.CULL_FACE)

    def _upload_frames(self, poses: np.ndarray, lengths: np.ndarray) -> None:
        """Write the ring frames of fish ``poses`` (K, 9) into the first K texture rows.

        A float32 product straight into buffers kept between frames (xyz and an unused w per
        texel), so no per-frame temporaries of the frames' size are allocated: fresh pages
        cost the kernel's zeroing."""
        k = len(poses)
        if len(self._staging) != k:
            self._staging = np.zeros((k, self.frame_rows, 4), dtype=np.float32)
            self._basis = np.zeros((k, self._frame_map.shape[1], 4), dtype=np.float32)
        np.copyto(self._basis[..., :3], self.model.net.pose_basis(poses, lengths),
                  casting="same_kind")
        np.matmul(self._frame_map, self._basis, out=self._staging)
        self.frames.write(self._staging, viewport=(0, 0, self.frame_rows, k))

    def release(self) -> None:
        for level in self.levels:
            for obj in level.resources():
                if obj is not None:
                    obj.release()
        for obj in (self.frames, self.patterns, self.body_program, self.body_lit_program,
                    self.fin_program, self.detail_fin_program):
            if obj is not None:
                obj.release()

"""The fish on the GPU: N deforming NURBS bodies, instanced, one draw per level of detail.

Per frame the only uploads are the control nets of all fish (one RGB32F texture, a row per
fish) and, per level, the indices of the fish drawn at that level; the vertex shader evaluates
the surface exactly from the constant per-vertex weights of :class:`aquarium.body.FishMesh`.
Bodies are drawn first, opaque; fins after them, blended and without depth writes, so a fin
never hides the body behind it and fins read as translucent.
"""

from __future__ import annotations

from dataclasses import dataclass

import moderngl
import numpy as np

from aquarium.body import FishMesh, FishModel
from aquarium.pose import POSITION
from aquarium.render import attributes as attr
from aquarium.render.appearance import FishAppearance
from aquarium.render.cameras import Camera
from aquarium.render.context import translucent_writes
from aquarium.render.lod import TARGET_EDGE_PX, bin_by_level, choose_levels, relative_edge_lengths
from aquarium.render.shaders import create_program
from aquarium.render.uniforms import FRAME

NETS_UNIT, INFO_UNIT, PATTERNS_UNIT = 1, 2, 3
VERTEX_FORMAT = "4i 4i 4i " + " ".join(["4f"] * 9) + " 3f"
# A bent fish stays inside the sphere around G that holds the straight fish, since bending
# only folds the body towards G; the margin covers the fins' flapping.
BOUND_MARGIN = 1.15


def vertex_rows(mesh: FishMesh) -> np.ndarray:
    """Interleaved vertex data (V, 51) float32 in :data:`attributes.FISH_VERTEX` order: the 12
    indices (their int32 bits), the 12 position, 12 du and 12 dv weights, then u, v, part."""
    columns = [
        mesh.indices.astype(np.int32).view(np.float32),
        mesh.weights,
        mesh.weights_du,
        mesh.weights_dv,
        mesh.uv,
        mesh.part.astype(np.float32)[:, None],
    ]
    return np.ascontiguousarray(np.hstack(columns), dtype=np.float32)


@dataclass
class _Level:
    """GPU data of one level: vertices, body and fin triangles, its instance list."""

    vertices: moderngl.Buffer
    body: moderngl.Buffer
    fins: moderngl.Buffer
    instances: moderngl.Buffer | None = None
    body_vao: moderngl.VertexArray | None = None
    fins_vao: moderngl.VertexArray | None = None
    body_triangles: int = 0
    fin_triangles: int = 0


class FishPass:
    """Draws K fish of one :class:`FishModel` with per-fish looks.

    Parameters
    ----------
    ctx : the GL context.
    model : the body model (its meshes are the levels of detail).
    target_edge_px : the level-of-detail target (see :mod:`aquarium.render.lod`).
    """

    def __init__(
        self, ctx: moderngl.Context, model: FishModel, target_edge_px: float = TARGET_EDGE_PX
    ):
        self.ctx = ctx
        self.model = model
        self.target_edge_px = target_edge_px
        self.program = create_program(
            ctx, "fish.vert", "fish.frag", attributes=(*attr.FISH_VERTEX, attr.FISH_INSTANCE)
        )
        FRAME.bind(self.program)
        self.program["u_nets"] = NETS_UNIT
        self.program["u_fish_info"] = INFO_UNIT
        self.program["u_patterns"] = PATTERNS_UNIT

        self.levels: list[_Level] = []
        for mesh in model.levels:
            fin_tri = np.all(mesh.part[mesh.triangles] == 1, axis=1)
            level = _Level(
                vertices=ctx.buffer(vertex_rows(mesh).tobytes()),
                body=ctx.buffer(np.ascontiguousarray(mesh.triangles[~fin_tri]).tobytes()),
                fins=ctx.buffer(np.ascontiguousarray(mesh.triangles[fin_tri]).tobytes()),
                body_triangles=int((~fin_tri).sum()),
                fin_triangles=int(fin_tri.sum()),
            )
            self.levels.append(level)

        rest = np.zeros(9)
        rest_net = model.control_nets(rest[None])[0]
        length = model.shape.length
        self.relative_edges = relative_edge_lengths(model.levels, rest_net, length)
        finest = model.levels[0].positions(rest_net)
        self.relative_radius = BOUND_MARGIN * np.linalg.norm(finest, axis=1).max() / length

        self.capacity = 0
        self.nets: moderngl.Texture | None = None
        self.info: moderngl.Texture | None = None
        self.patterns: moderngl.TextureArray | None = None
        self.appearance: FishAppearance | None = None
        self.triangles_drawn = 0
        self.fish_per_level = np.zeros(len(self.levels), dtype=np.int64)

    # -- resources ------------------------------------------------------------------------

    def _ensure_capacity(self, n_fish: int) -> None:
        """Grow the per-fish textures and instance buffers (doubling) to hold ``n_fish``."""
        if n_fish <= self.capacity:
            return
        capacity = max(16, 1 << int(np.ceil(np.log2(n_fish))))
        if self.nets is not None:
            self.nets.release()
        self.nets = self.ctx.texture((self.model.n_control, capacity), 3, dtype="f4")
        self.nets.filter = (moderngl.NEAREST, moderngl.NEAREST)
        for level in self.levels:
            for obj in (level.body_vao, level.fins_vao, level.instances):
                if obj is not None:
                    obj.release()
            level.instances = self.ctx.buffer(reserve=4 * capacity, dynamic=True)
            vertex_spec = (level.vertices, VERTEX_FORMAT, *attr.FISH_VERTEX)
            instance_spec = (level.instances, "1i/i", attr.FISH_INSTANCE)
            level.body_vao = self.ctx.vertex_array(
                self.program, [vertex_spec, instance_spec], index_buffer=level.body,
                index_element_size=4,
            )
            level.fins_vao = self.ctx.vertex_array(
                self.program, [vertex_spec, instance_spec], index_buffer=level.fins,
                index_element_size=4,
            )
        self.capacity = capacity
        if self.appearance is not None:
            self._upload_info(self.appearance)

    def set_appearance(self, appearance: FishAppearance) -> None:
        """Upload the looks of ``appearance.n_fish`` fish (done once, not per frame)."""
        self._ensure_capacity(appearance.n_fish)
        self.appearance = appearance
        patterns = appearance.patterns
        if self.patterns is not None:
            self.patterns.release()
        p, h, w, _ = patterns.shape
        self.patterns = self.ctx.texture_array((w, h, p), 3, np.ascontiguousarray(patterns))
        self.patterns.repeat_x = False  # along u: snout to tail, no wrap
        self.patterns.repeat_y = True  # around v: the seam v = 0 = 1 wraps
        self.patterns.build_mipmaps()
        self.patterns.filter = (moderngl.LINEAR_MIPMAP_LINEAR, moderngl.LINEAR)
        self._upload_info(appearance)

    def _upload_info(self, appearance: FishAppearance) -> None:
        if self.info is not None:
            self.info.release()
        rows = np.zeros((self.capacity, 3, 4), dtype=np.float32)
        rows[: appearance.n_fish] = appearance.info_rows()
        self.info = self.ctx.texture((3, self.capacity), 4, rows.tobytes(), dtype="f4")
        self.info.filter = (moderngl.NEAREST, moderngl.NEAREST)

    # -- per frame ------------------------------------------------------------------------

    def choose_levels(self, camera: Camera, centres: np.ndarray, lengths: np.ndarray) -> np.ndarray:
        """(K,) int level of each fish for ``camera``, -1 where its bounding sphere is outside
        the view. ``centres`` (K, 3) are the fish's G (m), ``lengths`` (K,) m."""
        radii = self.relative_radius * lengths
        visible = camera.spheres_visible(centres, radii)
        screen_lengths = lengths * camera.pixels_per_metre(centres)
        levels = choose_levels(screen_lengths, self.relative_edges, self.target_edge_px)
        return np.where(visible, levels, -1)

    def draw(self, camera: Camera, poses: np.ndarray, lengths: np.ndarray) -> None:
        """Draw fish ``poses`` (K, 9) radians of ``lengths`` (K,) m; K may not exceed the
        appearance's fish count. The frame block must be bound and the target in use."""
        poses = np.asarray(poses, dtype=np.float64).reshape(-1, 9)
        lengths = np.asarray(lengths, dtype=np.float64).reshape(-1)
        k = len(poses)
        self.triangles_drawn = 0
        self.fish_per_level[:] = 0
        if k == 0:
            return
        if self.appearance is None or k > self.appearance.n_fish:
            raise ValueError(f"{k} fish to draw but looks set for "
                             f"{0 if self.appearance is None else self.appearance.n_fish}")
        self._ensure_capacity(k)
        nets = self.model.control_nets(poses, lengths)
        self.nets.write(nets.astype(np.float32).tobytes(), viewport=(0, 0, nets.shape[1], k))

        order, starts = bin_by_level(self.choose_levels(camera, poses[:, POSITION], lengths),
                                     len(self.levels))
        counts = np.diff(starts)
        self.fish_per_level[:] = counts
        for level, start, count in zip(self.levels, starts, counts, strict=False):
            if count:
                level.instances.write(order[start : start + count].tobytes())
                self.triangles_drawn += int(count) * (level.body_triangles + level.fin_triangles)

        ctx = self.ctx
        self.nets.use(NETS_UNIT)
        self.info.use(INFO_UNIT)
        self.patterns.use(PATTERNS_UNIT)
        ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        self.program["u_fins"] = False
        for level, count in zip(self.levels, counts, strict=True):
            if count and level.body_triangles:
                level.body_vao.render(moderngl.TRIANGLES, instances=int(count))
        ctx.enable(moderngl.BLEND)
        ctx.blend_func = moderngl.SRC_ALPHA, moderngl.ONE_MINUS_SRC_ALPHA
        self.program["u_fins"] = True
        with translucent_writes(ctx.fbo, ids=True):  # a fin's ID marks the fish it belongs to
            for level, count in zip(self.levels, counts, strict=True):
                if count and level.fin_triangles:
                    level.fins_vao.render(moderngl.TRIANGLES, instances=int(count))
        ctx.disable(moderngl.BLEND)

    def release(self) -> None:
        for level in self.levels:
            for obj in (level.body_vao, level.fins_vao, level.instances, level.vertices,
                        level.body, level.fins):
                if obj is not None:
                    obj.release()
        for obj in (self.nets, self.info, self.patterns, self.program):
            if obj is not None:
                obj.release()

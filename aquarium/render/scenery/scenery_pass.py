"""GPU resources and draw calls for the scenery, the plants and the room.

``draw_static`` draws the rocks, driftwood and air stone (one indexed draw) and
``draw_room`` the room (one draw): both never change, so they belong in the scene's cached
background. ``draw_plants`` draws every leaf in one instanced triangle-strip draw, bent by
``time`` and by the fish nearest the plants (:meth:`set_plant_motion`), so it is drawn every
frame.
"""

from __future__ import annotations

import moderngl
import numpy as np

from aquarium.render import attributes as attr
from aquarium.render.scenery.layout import (
    PUSH_M,
    PUSH_RADIUS_M,
    PUSHING_FISH,
    SWAY_M,
    SceneryLayout,
    scenery_layout,
)
from aquarium.render.scenery.meshes import Mesh, leaf_template, scenery_mesh
from aquarium.render.scenery.room import room_mesh
from aquarium.render.shaders import create_program
from aquarium.render.uniforms import FRAME
from aquarium.render.water.caustics import CausticsTexture
from aquarium.tank import Tank

LEAF = "in_leaf"  # vec2 per vertex: along, across
LEAF_INSTANCE = ("in_base", "in_shape", "in_lean", attr.COLOUR)  # see shaders/plant.vert
LEAF_FACING_SPREAD = 0.6  # rad: leaves face the front glass, give or take this much


def leaf_instances(layout: SceneryLayout) -> np.ndarray:
    """(P, 12) float32 per-leaf rows: base (3), height, width, phase, facing, lean (2),
    colour (3)."""
    plants = layout.plants
    facing = LEAF_FACING_SPREAD * np.sin(3.0 * plants.phase)
    return np.hstack([
        plants.base, plants.height[:, None], plants.width[:, None], plants.phase[:, None],
        facing[:, None], plants.lean, plants.colour,
    ]).astype(np.float32)


def pushing_fish(poses: np.ndarray | None, boxes: np.ndarray) -> np.ndarray:
    """(PUSHING_FISH, 4) float32: G of the fish nearest the plants among ``poses`` (K, 9)
    with w = 1, unused rows 0; only fish within the push radius of one of ``boxes`` (n, 2, 3)
    count (the plant clusters' boxes: with 1000 fish, one box a leaf would cost ~5 ms)."""
    out = np.zeros((PUSHING_FISH, 4), dtype=np.float32)
    if poses is None or not len(poses):
        return out
    g = np.asarray(poses)[:, :3]
    # Distance from each G to each box: the length of how far it lies outside along each axis.
    outside = np.maximum(boxes[None, :, 0] - g[:, None], 0.0) + np.maximum(
        g[:, None] - boxes[None, :, 1], 0.0)
    distance = np.linalg.norm(outside, axis=2).min(axis=1)  # (K,)
    near = np.flatnonzero(distance < PUSH_RADIUS_M)
    if len(near) > PUSHING_FISH:
        near = near[np.argsort(distance[near], kind="stable")[:PUSHING_FISH]]
    out[:len(near), :3] = g[near]
    out[:len(near), 3] = 1.0
    return out


class SceneryPass:
    """The scenery of ``scenery_layout(tank, seed)`` and the room round ``tank``."""

    def __init__(self, ctx: moderngl.Context, tank: Tank, seed: int = 0):
        self.ctx = ctx
        self.layout = scenery_layout(tank, seed)
        self.plant_boxes = self.layout.plants.cluster_bounds(tank)
        self.static = create_program(
            ctx, "scenery.vert", "scenery.frag",
            attributes=(attr.POSITION, attr.NORMAL, attr.COLOUR))
        self.room = create_program(ctx, "room.vert", "scenery.frag",
                                   attributes=(attr.POSITION, attr.COLOUR))
        self.plants = create_program(ctx, "plant.vert", "scenery.frag",
                                     attributes=(LEAF, *LEAF_INSTANCE))
        for program in (self.static, self.room, self.plants):
            FRAME.bind(program)
            CausticsTexture.bind(program)
        self._objects: list = []
        self._counts: dict[int, int] = {}
        self._static = self._mesh_vao(self.static, scenery_mesh(self.layout),
                                      (attr.POSITION, attr.NORMAL, attr.COLOUR))
        self._room = self._mesh_vao(self.room, room_mesh(tank), (attr.POSITION, None,
                                                                  attr.COLOUR))
        template = ctx.buffer(leaf_template().tobytes())
        instances = ctx.buffer(leaf_instances(self.layout).tobytes())
        self._plants = ctx.vertex_array(self.plants, [
            (template, "2f", LEAF),
            (instances, "3f 4f 2f 3f/i", *LEAF_INSTANCE),
        ])
        self._objects += [template, instances, self._plants]
        self.n_leaves = len(self.layout.plants)
        self.plants["u_sway"] = SWAY_M
        self.plants["u_push"] = PUSH_M
        self.plants["u_push_radius"] = PUSH_RADIUS_M
        self.set_plant_motion(0.0, None)

    def _mesh_vao(self, program: moderngl.Program, mesh: Mesh, names) -> moderngl.VertexArray:
        vertices = self.ctx.buffer(mesh.interleaved().tobytes())
        indices = self.ctx.buffer(mesh.triangles.astype(np.int32).tobytes())
        # Unused attributes (None) are skipped with a padding of 3 floats.
        layout = " ".join("3f" if name else "12x" for name in names)
        vao = self.ctx.vertex_array(program, [(vertices, layout, *(n for n in names if n))],
                                    index_buffer=indices, index_element_size=4)
        self._objects += [vertices, indices, vao]
        self._counts[program.glo] = len(mesh.triangles)
        return vao

    @property
    def triangles(self) -> dict[str, int]:
        """Triangles each draw submits (static scenery, room, plants)."""
        return {"scenery": self._counts[self.static.glo], "room": self._counts[self.room.glo],
                "plants": self.n_leaves * (len(leaf_template()) - 2)}

    def set_plant_motion(self, time: float, poses: np.ndarray | None) -> None:
        """The plants' time (s) and the fish (poses (K, 9)) that may push their leaves."""
        self.plants["u_time"] = float(time)
        self.plants["u_fish"].write(pushing_fish(poses, self.plant_boxes).tobytes())

    def draw_static(self) -> None:
        self.ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        self._static.render(moderngl.TRIANGLES)

    def draw_room(self) -> None:
        self.ctx.enable(moderngl.DEPTH_TEST | moderngl.CULL_FACE)
        self._room.render(moderngl.TRIANGLES)

    def draw_plants(self) -> None:
        self.ctx.enable(moderngl.DEPTH_TEST)
        self.ctx.disable(moderngl.CULL_FACE)  # both sides of a leaf are seen
        self._plants.render(moderngl.TRIANGLE_STRIP, instances=self.n_leaves)
        self.ctx.enable(moderngl.CULL_FACE)

    def release(self) -> None:
        for obj in (*self._objects, self.static, self.room, self.plants):
            obj.release()

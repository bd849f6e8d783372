"""The scenery, plants and room as drawn: pixels read back and compared with the layout, the
baked room light and the bare tank."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from aquarium.render.cameras import OrbitCamera, OrthoCamera
from aquarium.render.context import RenderTarget
from aquarium.render.features import SceneFeatures
from aquarium.render.scene import Scene
from aquarium.render.scenery import room
from aquarium.render.scenery.layout import PUSH_RADIUS_M, PUSHING_FISH, keep_out_boxes
from aquarium.render.scenery.scenery_pass import pushing_fish
from aquarium.render.tank_pass import grid
from aquarium.tank import DEFAULT_TANK

SIZE = (320, 180)
NOTHING = SceneFeatures.minimal()
ONLY_SCENERY = replace(NOTHING, scenery=True)
ONLY_PLANTS = replace(NOTHING, plants=True)
ONLY_ROOM = replace(NOTHING, room=True)


def fish_poses(points) -> np.ndarray:
    """(K, 9) poses of straight fish with G at ``points`` (K, 3), heading +x."""
    points = np.atleast_2d(points)
    poses = np.zeros((len(points), 9))
    poses[:, :3] = points
    return poses


def draw(scene, camera, features, poses=None, time=0.0) -> np.ndarray:
    scene.set_features(features)
    target = RenderTarget(scene.ctx, camera.size)
    try:
        scene.render(target, camera, poses, time_s=time)
        return target.read_rgb().astype(int)
    finally:
        target.release()


@pytest.fixture(scope="module")
def full_scene(gl_context):
    scene = Scene(gl_context, seed=3, features=SceneFeatures.full())
    scene.set_fish_looks(2, seed=0)
    yield scene
    scene.release()


def test_the_minimal_scene_draws_nothing_of_the_scenery(ctx, full_scene, monkeypatch):
    camera = OrbitCamera.fit_tank(SIZE)
    poses = fish_poses([[0.0, 0.2, 0.0], [0.2, 0.1, -0.1]])
    full = draw(full_scene, camera, SceneFeatures.full(), poses)
    with monkeypatch.context() as patch:
        for name in ("draw_static", "draw_room", "draw_plants", "set_plant_motion"):
            patch.setattr(full_scene.scenery, name, _refuse)
        minimal = draw(full_scene, camera, NOTHING, poses, time=2.0)
        again = draw(full_scene, camera, NOTHING, poses, time=5.0)  # the cached background
    # The same picture as a scene that never had the scenery on, and time changes nothing.
    bare = Scene(ctx, seed=3)
    bare.set_fish_looks(2, seed=0)
    try:
        np.testing.assert_array_equal(minimal, draw(bare, camera, NOTHING, poses))
    finally:
        bare.release()
    np.testing.assert_array_equal(minimal, again)
    assert np.any(full != minimal)


def _refuse(*args, **kwargs):
    raise AssertionError("the minimal scene must not use the scenery pass")


def test_the_full_scene_is_the_same_for_a_seed_and_another_seed_moves_the_scenery(ctx):
    camera = OrbitCamera.fit_tank(SIZE)
    pictures = []
    for seed in (3, 3, 4):
        scene = Scene(ctx, seed=seed, features=SceneFeatures.full())
        try:
            pictures.append(draw(scene, camera, SceneFeatures.full(), time=1.5))
        finally:
            scene.release()
    np.testing.assert_array_equal(pictures[0], pictures[1])
    assert np.mean(np.any(pictures[0] != pictures[2], axis=-1)) > 0.01


def _box_mask(camera, boxes: np.ndarray, shape, pad_px: float = 1.5) -> np.ndarray:
    """(H, W) bool: the pixels inside the image rectangles of ``boxes`` (m, 2, 3), from the
    projections of their 8 corners (exact for an orthographic camera), grown by ``pad_px``."""
    rows, cols = np.mgrid[0:shape[0], 0:shape[1]] + 0.5
    mask = np.zeros(shape, dtype=bool)
    for lower, upper in boxes:
        corners = np.array([[x, y, z] for x in (lower[0], upper[0]) for y in (lower[1], upper[1])
                            for z in (lower[2], upper[2])])
        px = camera.project(corners)
        (c0, r0), (c1, r1) = px.min(axis=0) - pad_px, px.max(axis=0) + pad_px
        mask |= (cols >= c0) & (cols <= c1) & (rows >= r0) & (rows <= r1)
    return mask


@pytest.mark.parametrize("view", ["top", "front"])
def test_scenery_is_drawn_inside_its_keep_out_boxes_and_every_rock_shows(full_scene, view):
    camera = OrthoCamera.fit_tank(view, SIZE)
    bare = draw(full_scene, camera, NOTHING)
    rocks = draw(full_scene, camera, ONLY_SCENERY)
    changed = np.any(rocks != bare, axis=-1)
    boxes = keep_out_boxes(full_scene.scenery.layout)
    hard = boxes[:len(boxes) - len(full_scene.scenery.layout.plants)]
    assert not np.any(changed & ~_box_mask(camera, hard, changed.shape))
    if view == "top":  # from above, nothing hides a rock's middle
        for rock in full_scene.scenery.layout.rocks:
            col, row = camera.project(rock.centre)
            assert changed[int(row), int(col)]


def test_leaves_stay_in_their_boxes_while_they_sway_and_fish_push_them(full_scene):
    layout = full_scene.scenery.layout
    boxes = layout.plants.bounds(DEFAULT_TANK)
    # A fish in front of the tallest cluster, as close as the keep-out lets a small one come.
    tallest = int(np.argmax(layout.plants.height))
    near = layout.plants.base[tallest] + [0.0, 0.15, 0.08]
    for view in ("top", "front"):
        camera = OrthoCamera.fit_tank(view, SIZE)
        for time in (0.0, 0.7, 1.9, 3.3):
            for poses in (None, fish_poses(near)):
                without = draw(full_scene, camera, NOTHING, poses, time)
                leaves = draw(full_scene, camera, ONLY_PLANTS, poses, time)
                changed = np.any(leaves != without, axis=-1)
                assert changed.sum() > 50  # the leaves are in the picture at all
                assert not np.any(changed & ~_box_mask(camera, boxes, changed.shape))


def test_leaves_move_with_time_and_bend_away_from_a_fish(full_scene):
    layout = full_scene.scenery.layout
    camera = OrthoCamera.fit_tank("front", SIZE)
    tallest = int(np.argmax(layout.plants.height))
    near = fish_poses(layout.plants.base[tallest] + [0.0, 0.15, 0.08])
    far = fish_poses([0.0, 0.3, 0.2])
    far[0, 0] = -layout.plants.base[tallest, 0]  # the other side of the tank, out of reach

    def leaf_pixels(poses, time):
        without = draw(full_scene, camera, NOTHING, poses, time)
        return np.any(draw(full_scene, camera, ONLY_PLANTS, poses, time) != without, axis=-1)

    still = leaf_pixels(far, 1.0)
    assert np.any(still != leaf_pixels(far, 1.6))  # the current sways them
    np.testing.assert_array_equal(still, leaf_pixels(far, 1.0))
    assert np.any(still != leaf_pixels(near, 1.0))  # the near fish pushes them


def test_pushing_fish_are_the_nearest_within_reach_of_a_leaf():
    boxes = np.array([[[0.0, 0.0, 0.0], [0.1, 0.2, 0.1]]])
    inside_reach = [[0.15, 0.1, 0.05], [0.05, 0.25, 0.05]]  # 0.05 m away each
    out_of_reach = [[0.3, 0.1, 0.05]]  # 0.2 m away
    rows = pushing_fish(fish_poses(inside_reach + out_of_reach), boxes)
    assert rows.shape == (PUSHING_FISH, 4)
    np.testing.assert_allclose(rows[:2, :3], inside_reach)
    np.testing.assert_array_equal(rows[:, 3], [1, 1] + [0] * (PUSHING_FISH - 2))
    crowd = fish_poses([[0.1 + 0.01 * i, 0.1, 0.05] for i in range(12)])  # 0 to 0.11 m away
    rows = pushing_fish(crowd, boxes)
    assert rows[:, 3].sum() == PUSHING_FISH
    distances = np.maximum(rows[:, 0] - 0.1, 0)
    assert distances.max() < PUSH_RADIUS_M
    np.testing.assert_allclose(np.sort(distances), 0.01 * np.arange(PUSHING_FISH), atol=1e-6)
    assert not pushing_fish(None, boxes).any()


def _ray_meets_box(origin, points, lower, upper) -> np.ndarray:
    """(n,) bool: whether the segment from ``origin`` (3,) to each of ``points`` (n, 3) passes
    through the box [lower, upper] (slab test)."""
    d = points - origin
    with np.errstate(divide="ignore", invalid="ignore"):
        t0, t1 = (lower - origin) / d, (upper - origin) / d
    t0, t1 = np.nan_to_num(t0, nan=-np.inf), np.nan_to_num(t1, nan=np.inf)
    enter = np.minimum(t0, t1).max(axis=1)
    leave = np.maximum(t0, t1).min(axis=1)
    return (enter <= leave) & (leave >= 0) & (enter <= 1)


def test_the_room_wall_shows_its_baked_light_and_the_void_without_it(full_scene):
    camera = OrbitCamera.fit_tank(SIZE)
    # A grid vertex of the wall behind the tank, in the picture, that the tank and its stand
    # do not hide.
    (x0, _, z0), (x1, h, z1) = DEFAULT_TANK.lower, DEFAULT_TANK.upper
    wall_z = z0 - room.WALL_GAP_M
    floor_y = -room.BASE_FRAME_M - room.STAND_HEIGHT_M
    wall = room.box_faces((-room.ROOM_HALF_WIDTH_M, floor_y, wall_z),
                          (room.ROOM_HALF_WIDTH_M, room.CEILING_M, room.ROOM_FRONT_M),
                          inward=True)[1]
    origin, edge_a, edge_b = (np.asarray(v, dtype=np.float64) for v in wall)
    cells = tuple(int(np.ceil(np.linalg.norm(e) * room.CELLS_PER_METRE)) for e in (edge_a, edge_b))
    vertices = np.unique(grid(origin, edge_a, edge_b, cells).round(9), axis=0)
    assert len(vertices) == (cells[0] + 1) * (cells[1] + 1)
    pixels = camera.project(vertices)
    pad = room.STAND_OVERHANG_M + 0.01
    hidden = _ray_meets_box(camera.position, vertices, np.array([x0 - pad, floor_y, z0 - pad]),
                            np.array([x1 + pad, h + room.FRAME_M + 0.01, z1 + pad]))
    seen = ((pixels[:, 0] > 2) & (pixels[:, 0] < SIZE[0] - 2) & (pixels[:, 1] > 2)
            & (pixels[:, 1] < SIZE[1] - 2) & ~hidden)
    assert seen.any()
    point = vertices[seen][0]
    col, row = pixels[seen][0]
    expected = room.WALL_ALBEDO * room.room_light(point[None], np.array([[0.0, 0.0, 1.0]]),
                                                  DEFAULT_TANK)[0]
    picture = draw(full_scene, camera, ONLY_ROOM)
    # The pixel centre lies within a pixel of the vertex; the light varies by far less than
    # a grey level across a pixel there, so what remains is 8-bit rounding.
    np.testing.assert_allclose(picture[int(row), int(col)], 255 * expected, atol=1.5)
    void = draw(full_scene, camera, NOTHING)
    background = np.asarray(full_scene.lighting.background) * 255
    np.testing.assert_allclose(void[int(row), int(col)], background, atol=1.0)

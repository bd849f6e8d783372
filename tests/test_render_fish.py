"""The fish pass against the body model: silhouettes, depth order, the empty tank, LOD."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from aquarium.body import FishModel
from aquarium.body.model import fin_detail
from aquarium.render.appearance import fish_appearance
from aquarium.render.cameras import OrbitCamera, OrthoCamera
from aquarium.render.context import RenderTarget
from aquarium.render.lod import (
    OUTLINE_TOLERANCE_PX,
    RENDER_LEVELS,
    bin_by_level,
    choose_levels,
)
from aquarium.render.scene import Scene
from aquarium.views import OrthoView


@pytest.fixture(scope="module")
def scene(gl_context):
    scene = Scene(gl_context, model=FishModel())
    yield scene
    scene.release()


def iou(a: np.ndarray, b: np.ndarray) -> float:
    return float(np.logical_and(a, b).sum() / np.logical_or(a, b).sum())


def flat_looks(n_fish: int, colours: np.ndarray):
    """Looks where fish i is one flat colour ``colours[i]`` (rgb 0..1): body, fins, no tint."""
    looks = fish_appearance(n_fish, seed=0)
    rows, cols = looks.patterns.shape[1:3]
    looks.patterns = np.broadcast_to(
        (np.asarray(colours)[:, None, None, :] * 255).astype(np.uint8), (n_fish, rows, cols, 3)
    ).copy()
    looks.layer = np.arange(n_fish, dtype=np.int32)
    looks.mirror[:] = False
    looks.tint[:] = 1.0
    looks.fin[:, :3] = colours
    looks.fin[:, 3] = 1.0
    return looks


# A bent, pitched, turned fish: the silhouette must follow the deformation, not a rest pose.
POSE = np.array([0.02, 0.22, -0.01, np.radians(35), np.radians(12), 0.25, -0.2, 0.3, 0.35])


# The body model with the renderer's levels: its CPU silhouettes are filled from the very
# tessellations the renderer draws.
RENDER_MODEL = FishModel(levels=tuple((a, b, fin_detail(b)) for a, b in RENDER_LEVELS))


@pytest.mark.parametrize("view_name", ["top", "front"])
@pytest.mark.parametrize("level", range(len(RENDER_LEVELS)))
def test_orthographic_fish_covers_the_cpu_silhouette(ctx, scene, view_name, level):
    view = OrthoView(view_name, (360, 240), (POSE[0], POSE[2] if view_name == "top" else POSE[1]),
                     1400.0)
    camera = OrthoCamera(view)
    target = RenderTarget(ctx, view.size, ids=True)
    scene.set_fish_looks(1, seed=3)
    # Force the level under test: choose by a tolerance that only it and finer ones satisfy.
    errors = scene.fish.relative_errors
    screen = 0.2 * view.pixels_per_metre
    scene.fish.outline_tolerance_px = errors[level] * screen * (1.0001 if level else 0.5)
    try:
        scene.render(target, camera, POSE[None], np.array([0.2]))
        assert scene.fish.fish_per_level[level] == 1
        mask = target.read_ids() == 1
    finally:
        scene.fish.outline_tolerance_px = OUTLINE_TOLERANCE_PX
        target.release()
    expected = RENDER_MODEL.silhouette(POSE, view, length=0.2, fins=True, level=level) > 0
    assert expected.sum() > 4000  # the fish is big in the image
    assert iou(mask, expected) >= 0.97
    if RENDER_LEVELS[level] == (18, 16):  # the default level the extractor matches against
        default = scene.fish.model.silhouette(POSE, view, length=0.2) > 0
        assert iou(mask, default) >= 0.95


@pytest.mark.parametrize("upper_first", [True, False])
def test_the_nearer_fish_wins_where_two_overlap(ctx, scene, upper_first):
    # Two fish crossing at right angles, one above the other; the top camera sees the upper.
    upper = np.array([0.0, 0.30, 0.0, 0.0, 0.0, 0, 0, 0, 0])
    lower = np.array([0.02, 0.12, 0.03, np.radians(90), 0.0, 0, 0, 0, 0])
    poses = np.stack([upper, lower] if upper_first else [lower, upper])
    red, blue = np.array([0.9, 0.1, 0.1]), np.array([0.1, 0.1, 0.9])
    colours = np.stack([red, blue] if upper_first else [blue, red])
    scene.fish.set_appearance(flat_looks(2, colours))
    view = OrthoView("top", (320, 320), (0.0, 0.0), 1200.0)
    target = RenderTarget(ctx, view.size, ids=True)
    try:
        scene.render(target, OrthoCamera(view), poses, np.array([0.2, 0.2]))
        ids, rgb = target.read_ids(), target.read_rgb().astype(int)
    finally:
        target.release()
    upper_id = 1 if upper_first else 2
    model = scene.fish.model
    both = (model.silhouette(upper, view, 0.2) > 0) & (model.silhouette(lower, view, 0.2) > 0)
    core = both & (np.roll(both, 3, 0) & np.roll(both, -3, 0) & np.roll(both, 3, 1)
                   & np.roll(both, -3, 1))  # away from the edges of the overlap
    assert core.sum() > 200
    assert np.mean(ids[core] == upper_id) > 0.99
    # Lit and seen through water the colours change, but red stays red and blue blue.
    assert np.all(rgb[core][:, 0] > rgb[core][:, 2])
    # Where only the lower fish is, it is visible (blue).
    only_lower = (model.silhouette(lower, view, 0.2) > 0) & ~(model.silhouette(upper, view, 0.2)
                                                                > 0)
    assert np.mean(ids[only_lower] == 3 - upper_id) > 0.97


def test_perspective_depth_order_follows_distance_not_draw_order(ctx, scene):
    camera = OrbitCamera.fit_tank((320, 180))
    # Two fish on the camera's line of sight through the tank centre, the first farther away.
    eye = camera.position
    direction = np.asarray(camera.target) - eye
    direction /= np.linalg.norm(direction)
    far = eye + direction * (camera.distance + 0.1)
    near = eye + direction * (camera.distance - 0.1)
    poses = np.zeros((2, 9))
    poses[0, :3], poses[1, :3] = far, near
    scene.fish.set_appearance(flat_looks(2, np.array([[0.1, 0.9, 0.1], [0.9, 0.1, 0.9]])))
    target = RenderTarget(ctx, camera.size, ids=True)
    try:
        scene.render(target, camera, poses, np.array([0.2, 0.2]))
        ids = target.read_ids()
    finally:
        target.release()
    col, row = np.round(camera.project(near)).astype(int)
    window = ids[row - 2 : row + 3, col - 2 : col + 3]
    assert np.all(window == 2)  # the near fish (index 1)
    assert np.count_nonzero(ids == 1) > 0  # the far fish shows round the near one


def test_empty_tank_has_no_fish_pixels(ctx, scene):
    target = RenderTarget(ctx, (320, 180), ids=True)
    try:
        for camera in (OrbitCamera.fit_tank((320, 180)), OrthoCamera.fit_tank("top", (320, 180))):
            scene.render(target, camera, np.zeros((0, 9)))
            assert np.count_nonzero(target.read_ids()) == 0
            rgb = target.read_rgb()
            assert rgb.std() > 5  # the tank itself was drawn (gravel, walls), not a blank
    finally:
        target.release()


def test_fish_ids_cover_every_fish_in_view(ctx, scene):
    rng = np.random.default_rng(7)
    k = 12
    poses = np.zeros((k, 9))
    poses[:, 0] = np.linspace(-0.35, 0.35, k)
    poses[:, 1] = rng.uniform(0.1, 0.35, k)
    poses[:, 2] = rng.uniform(-0.1, 0.1, k)
    poses[:, 3] = np.pi / 2  # all facing -z: thin in x, so they never overlap in the top view
    scene.set_fish_looks(k, seed=1)
    camera = OrthoCamera.fit_tank("top", (640, 360))
    target = RenderTarget(ctx, camera.size, ids=True)
    try:
        scene.render(target, camera, poses, np.full(k, 0.1))
        ids = target.read_ids()
    finally:
        target.release()
    assert set(np.unique(ids)) == set(range(k + 1))
    # Each fish's pixels sit round its own G in the image.
    for i in range(k):
        rows, cols = np.nonzero(ids == i + 1)
        gcol, grow = camera.project(poses[i, :3])
        assert abs(np.median(cols) - gcol) < 8


def test_lod_picks_coarser_levels_for_smaller_fish():
    errors = np.array([0.02, 0.05, 0.1, 0.2])
    lengths_px = np.array([2000.0, 400.0, 150.0, 80.0, 30.0, 5.0])
    levels = choose_levels(lengths_px, errors, tolerance_px=9.0)
    # 2000 px: nothing fits -> finest; 400 * 0.02 = 8 fits only level 0; 150: level 1 (7.5);
    # 80: level 2 (8); 30 and 5: coarsest (6, 1).
    assert levels.tolist() == [0, 0, 1, 2, 3, 3]
    order, starts = bin_by_level(np.array([2, -1, 0, 2, 3, 0]), 4)
    assert order.tolist() == [2, 5, 0, 3, 4]
    assert starts.tolist() == [0, 2, 2, 4, 5]


def test_culling_drops_fish_outside_the_view(ctx, scene):
    camera = OrthoCamera(OrthoView("top", (200, 200), (0.0, 0.0), 1000.0))
    poses = np.zeros((3, 9))
    poses[:, 1] = 0.2
    poses[1, 0] = 0.5  # 0.4 m beyond the right edge of a 0.2 m wide view
    poses[2, 0] = 0.15  # the snout (0.057 m ahead of G) pokes into view
    levels = scene.fish.choose_levels(camera, poses[:, :3], np.full(3, 0.2))
    assert levels[0] >= 0 and levels[1] == -1 and levels[2] >= 0


def test_level_choice_by_size_on_screen(ctx, scene):
    # A fish a quarter of a 1280 x 720 screen long gets the finest level; a 0.05 m fish seen
    # across the whole tank the coarsest; levels never get finer as fish get smaller.
    errors = scene.fish.relative_errors
    assert np.all(np.diff(errors) > 0)
    lengths_px = np.array([640.0, 400.0, 200.0, 120.0, 50.0, 10.0])
    levels = choose_levels(lengths_px, errors)
    assert levels[0] == 0 and levels[-2] == len(errors) - 1
    assert np.all(np.diff(levels) >= 0)
    # Every level is used for some size, and each keeps its outline within the tolerance.
    sizes = np.geomspace(20.0, 1500.0, 400)
    chosen = choose_levels(sizes, errors)
    assert set(chosen.tolist()) == set(range(len(errors)))
    fits = sizes * errors[chosen] <= OUTLINE_TOLERANCE_PX
    assert np.all(fits | (chosen == 0))


def test_bin_by_level_orders_fish_nearest_first_within_a_level():
    levels = np.array([1, 0, 1, -1, 1, 0])
    depth = np.array([3.0, 2.0, 1.0, 0.5, 2.0, 1.0])
    order, starts = bin_by_level(levels, 2, depth)
    assert order.tolist() == [5, 1, 2, 4, 0]
    assert starts.tolist() == [0, 2, 5]


def test_vertex_lit_levels_shade_like_per_pixel_lighting(ctx, scene):
    # The coarse levels light their bodies per vertex; on the same fish the picture must match
    # the per-pixel lighting closely (same pixels covered, nearly the same colours).
    from aquarium.render.fish_pass import FishPass

    level = scene.fish.vertex_lit_from
    view = OrthoView("front", (360, 240), (POSE[0], POSE[1]), 1400.0)
    camera = OrthoCamera(view)
    per_pixel = FishPass(ctx, scene.fish.model, vertex_lit_from=len(RENDER_LEVELS))
    pictures = []
    vertex_lit = scene.fish
    target = RenderTarget(ctx, view.size, ids=True)
    try:
        for fish in (vertex_lit, per_pixel):
            fish.outline_tolerance_px = (fish.relative_errors[level] * 0.2
                                         * view.pixels_per_metre * 1.0001)
            fish.set_appearance(fish_appearance(1, seed=5))
            scene.fish = fish
            scene.render(target, camera, POSE[None], np.array([0.2]))
            assert fish.fish_per_level[level] == 1
            pictures.append((target.read_ids() == 1, target.read_rgb().astype(float)))
    finally:
        scene.fish = vertex_lit
        vertex_lit.outline_tolerance_px = OUTLINE_TOLERANCE_PX
        per_pixel.release()
        target.release()
    (mask_a, rgb_a), (mask_b, rgb_b) = pictures
    assert mask_a.sum() > 3000 and np.array_equal(mask_a, mask_b)
    difference = np.abs(rgb_a[mask_a] - rgb_b[mask_a])
    assert difference.mean() < 6.0
    assert np.percentile(difference, 95) < 25.0
    assert rgb_a[mask_a].std() > 10  # shaded and patterned, not flat


def scattered_fish(scene, n: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """``n`` fish of 0.2 m at seeded places, headings and bends inside the tank, given their
    looks; returns poses (n, 9) and lengths (n,)."""
    scene.set_fish_looks(n, seed=seed)
    rng = np.random.default_rng(seed)
    poses = np.zeros((n, 9))
    poses[:, :3] = rng.uniform([-0.35, 0.05, -0.15], [0.35, 0.4, 0.15], (n, 3))
    poses[:, 3] = rng.uniform(-np.pi, np.pi, n)
    poses[:, 5:] = rng.uniform(-0.3, 0.3, (n, 4))
    return poses, np.full(n, 0.2)


def test_moving_still_and_cached_frames_draw_the_same_picture(ctx, scene):
    # Three ways to a frame: a camera that just moved (bodies before the tank), the first
    # still frame (tank alone, kept) and the frames after it (tank copied from the cache).
    # They must give one picture.
    camera = OrbitCamera.fit_tank((480, 270))
    target = RenderTarget(ctx, camera.size)
    poses, lengths = scattered_fish(scene, 12, seed=8)
    try:
        scene.render(target, camera)
        empty = target.read_rgb().astype(int)
        # The camera was elsewhere, then holds still for three frames.
        scene.render(target, dataclasses.replace(camera, yaw=camera.yaw + 0.2), poses, lengths)
        pictures = []
        for _ in range(3):
            scene.render(target, camera, poses, lengths)
            pictures.append(target.read_rgb().astype(int))
    finally:
        target.release()
    moved, first_still, cached = pictures
    assert (np.abs(moved - empty).max(axis=2) > 30).mean() > 0.05  # the fish are there
    for picture in (first_still, cached):
        assert np.abs(picture - moved).max() <= 1


def test_a_clipped_frame_matches_inside_and_leaves_the_kept_tank_whole(ctx, scene):
    # A window's opaque panel covers the left of the view: frames drawn with ``visible`` must
    # equal the full picture inside it, and the tank kept from a clipped still frame must give
    # a full frame (a screenshot) identical to one never clipped.
    camera = OrbitCamera.fit_tank((320, 180))
    target = RenderTarget(ctx, camera.size)
    poses, lengths = scattered_fish(scene, 10, seed=3)
    left = 90
    visible = (left, 0, camera.size[0] - left, camera.size[1])
    moved = dataclasses.replace(camera, yaw=camera.yaw + 0.2)
    try:
        scene.render(target, moved, poses, lengths)
        scene.render(target, camera, poses, lengths)
        reference = target.read_rgb().astype(int)
        scene.render(target, moved, poses, lengths, visible=visible)  # moving, clipped
        moving_clipped = target.read_rgb().astype(int)
        scene.render(target, camera, poses, lengths, visible=visible)  # still: tank kept
        still_clipped = target.read_rgb().astype(int)
        scene.render(target, camera, poses, lengths, visible=visible)  # from the kept tank
        cached_clipped = target.read_rgb().astype(int)
        scene.render(target, camera, poses, lengths)  # a screenshot: the whole view
        whole = target.read_rgb().astype(int)
    finally:
        target.release()
    # read_rgb is top row first; GL x is the column, so the clip is on the columns.
    for picture in (still_clipped, cached_clipped):
        assert np.abs(picture[:, left:] - reference[:, left:]).max() <= 1
    assert np.abs(whole - reference).max() <= 1
    # A moving camera draws nothing left of the clip: only the cleared background is there,
    # where the full picture has the tank.
    background = np.round(np.asarray(scene.lighting.background) * 255)
    assert np.abs(moving_clipped[:, :left] - background).max() <= 1
    assert np.abs(reference[:, :left] - background).max() > 30
    assert np.abs(moving_clipped[:, left:] - reference[:, left:]).max() > 0  # the view moved


def test_fish_are_cut_at_the_glass(ctx, scene):
    # Two fish of 0.2 m whose tails reach past the glass (the soft tail fin reaches a quarter
    # of a body length past the body): one heading -x with G 0.1 m inside the +x glass, one
    # heading -z with G 0.1 m inside the +z (front) glass, both 0.19 m from the snout to the
    # fin's tip behind G. Seen from above, no fish pixel lies past the glass; each is drawn
    # up to it.
    tank = scene.tank
    poses = np.zeros((2, 9))
    poses[0, :4] = [tank.upper[0] - 0.1, 0.2, -0.05, np.pi]
    poses[1, :4] = [-0.1, 0.2, tank.upper[2] - 0.1, np.pi / 2]
    scene.set_fish_looks(2, seed=1)
    camera = OrthoCamera.fit_tank("top", (640, 360))
    target = RenderTarget(ctx, camera.size, ids=True)
    try:
        scene.render(target, camera, poses, np.full(2, 0.2))
        ids = target.read_ids()
    finally:
        target.release()
    glass_col = camera.project(np.array([tank.upper[0], 0.2, 0.0]))[0]
    outside_col = camera.project(np.array([tank.upper[0] + 0.1, 0.2, 0.0]))[0]
    glass_row = camera.project(np.array([0.0, 0.2, tank.upper[2]]))[1]
    outside_row = camera.project(np.array([0.0, 0.2, tank.upper[2] + 0.1]))[1]
    rows, cols = np.nonzero(ids == 1)
    beyond = (cols - glass_col) * np.sign(outside_col - glass_col)
    assert beyond.max() <= 1.0  # the glass's own pixel column, where the cut falls
    assert beyond.max() >= -2.0  # drawn up to it
    rows, cols = np.nonzero(ids == 2)
    beyond = (rows - glass_row) * np.sign(outside_row - glass_row)
    assert beyond.max() <= 1.0
    assert beyond.max() >= -2.0

"""Scene options the window toggles, and per-fish looks that survive a change of fish count."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from aquarium.render.appearance import fish_appearance
from aquarium.render.cameras import OrbitCamera, OrthoCamera
from aquarium.render.context import RenderTarget
from aquarium.render.selection_halo import HALO_COLOUR, HALO_PX
from aquarium.render.tank_pass import GLASS_EDGE_COLOUR
from aquarium.views import OrthoView


def render(ctx, scene, camera, poses=None) -> np.ndarray:
    target = RenderTarget(ctx, camera.size)
    try:
        scene.render(target, camera, poses)
        return target.read_rgb().astype(int)
    finally:
        target.release()


def test_glass_and_fog_toggles_change_the_picture(ctx, scene):
    camera = OrthoCamera.fit_tank("front", (320, 180))
    with_all = render(ctx, scene, camera)
    try:
        scene.set_options(fog=True, glass=False)
        no_glass = render(ctx, scene, camera)
        scene.set_options(fog=False, glass=True)
        no_fog = render(ctx, scene, camera)
    finally:
        scene.set_options(fog=True, glass=True)
    again = render(ctx, scene, camera)
    np.testing.assert_array_equal(with_all, again)  # the toggles leave nothing behind
    # The glass edges are the only difference without glass: pixels of the edge colour.
    differs = np.any(with_all != no_glass, axis=-1)
    assert differs.any()
    edge = np.asarray(GLASS_EDGE_COLOUR[:3]) * 255
    assert np.abs(with_all[differs] - edge).max(axis=1).mean() < 60
    # Fog fades what lies behind water towards the water's colour; without it the tank's
    # pixels stand farther from that colour.
    water = np.asarray(scene.lighting.water_colour) * 255
    inside = np.any(with_all != no_fog, axis=-1)
    assert inside.mean() > 0.5  # most of the picture is seen through water
    assert (np.linalg.norm(no_fog[inside] - water, axis=1).mean()
            > np.linalg.norm(with_all[inside] - water, axis=1).mean())


def test_take_keeps_each_fishs_looks_and_shares_the_patterns():
    pool = fish_appearance(50, seed=3)
    picked = pool.take(np.array([7, 2, 41]))
    assert picked.patterns is pool.patterns
    np.testing.assert_array_equal(picked.layer, pool.layer[[7, 2, 41]])
    np.testing.assert_array_equal(picked.tint, pool.tint[[7, 2, 41]])


@pytest.mark.parametrize("camera", [
    OrthoCamera(OrthoView("top", (320, 180), (0.0, 0.0), 600.0)),
    OrbitCamera.fit_tank((320, 180)),
], ids=["top", "perspective"])
def test_the_selected_fish_gets_a_rim_outside_its_body_and_nothing_else_changes(
        ctx, scene, camera):
    poses = np.zeros((2, 9))
    poses[:, 0] = [-0.2, 0.2]  # tails and snouts stay on their own side of the middle
    poses[:, 1] = 0.2
    poses[1, 5:] = np.radians([10.0, 15.0, 20.0, 25.0])  # bent: the rim follows the body
    scene.set_fish_looks(2, seed=1)
    empty = render(ctx, scene, camera)
    plain = render(ctx, scene, camera, poses)
    bodies = render_bodies(ctx, scene, camera, poses)
    scene.selected = 1
    try:
        marked = render(ctx, scene, camera, poses)
    finally:
        scene.selected = None
    body = np.any(bodies != empty, axis=-1)
    fins = np.any(plain != bodies, axis=-1)
    changed = np.any(marked != plain, axis=-1)
    width = camera.size[0]
    assert not changed[:, : width // 2].any()  # the other fish is untouched
    assert not (changed & body).any()  # so is every pixel of the selected fish's body
    # The rim hugs the body: every changed pixel lies within the halo's width (plus the
    # pixel a rasterised edge can round by) of the body; outside the translucent fins (which
    # show it through them) it has the halo's colour.
    reach = int(np.ceil(HALO_PX)) + 1
    kernel = np.ones((2 * reach + 1, 2 * reach + 1), np.uint8)
    near = cv2.dilate(body.astype(np.uint8), kernel).astype(bool)
    assert not (changed & ~near).any()
    outline = body & ~cv2.erode(body.astype(np.uint8), np.ones((3, 3), np.uint8)).astype(bool)
    rim = changed & ~fins
    assert rim.sum() > 0.5 * HALO_PX * outline[:, width // 2:].sum()  # most of the way round
    halo = np.round(np.asarray(HALO_COLOUR[:3]) * 255)
    np.testing.assert_array_equal(marked[rim], np.broadcast_to(halo, marked[rim].shape))


def render_bodies(ctx, scene, camera, poses) -> np.ndarray:
    """The picture with the fish's bodies alone (no fins), nothing selected."""
    draw_fins, scene.fish.draw_fins = scene.fish.draw_fins, lambda: None
    try:
        return render(ctx, scene, camera, poses)
    finally:
        scene.fish.draw_fins = draw_fins


def test_a_fish_absent_from_a_frame_is_not_drawn(ctx, scene):
    camera = OrthoCamera(OrthoView("top", (320, 180), (0.0, 0.0), 600.0))
    poses = np.zeros((2, 9))
    poses[:, 0] = [-0.2, 0.2]
    poses[:, 1] = 0.2
    scene.set_fish_looks(2, seed=1)
    both = render(ctx, scene, camera, poses)
    alone = poses.copy()
    alone[1] = np.nan
    left_only = render(ctx, scene, camera, alone)
    empty = render(ctx, scene, camera, None)
    right = slice(160, 320)
    np.testing.assert_array_equal(left_only[:, right], empty[:, right])
    np.testing.assert_array_equal(left_only[:, :160], both[:, :160])

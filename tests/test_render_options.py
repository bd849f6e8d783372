"""Scene options the window toggles, and per-fish looks that survive a change of fish count."""

from __future__ import annotations

import numpy as np

from aquarium.render.appearance import fish_appearance
from aquarium.render.cameras import OrthoCamera
from aquarium.render.context import RenderTarget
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
    lit = picked.highlighted(1, 1.5)
    np.testing.assert_allclose(lit.tint[1], np.minimum(picked.tint[1] * 1.5, 4.0), rtol=1e-6)
    np.testing.assert_array_equal(lit.tint[[0, 2]], picked.tint[[0, 2]])


def test_highlight_brightens_only_the_selected_fish(ctx, scene):
    camera = OrthoCamera(OrthoView("top", (320, 180), (0.0, 0.0), 600.0))
    poses = np.zeros((2, 9))
    poses[:, 0] = [-0.2, 0.2]  # tails and snouts stay on their own side of col 160
    poses[:, 1] = 0.2
    pool = fish_appearance(2, seed=1)
    scene.fish.set_appearance(pool)
    plain = render(ctx, scene, camera, poses)
    patterns_texture = scene.fish.patterns
    scene.fish.set_appearance(pool.highlighted(1, 1.6))
    assert scene.fish.patterns is patterns_texture  # only the per-fish rows were rewritten
    lit = render(ctx, scene, camera, poses)
    left, right = slice(0, 160), slice(160, 320)
    assert np.array_equal(plain[:, left], lit[:, left])
    assert lit[:, right].sum() > plain[:, right].sum()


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

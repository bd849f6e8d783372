"""Light, water and fish up close: each addition draws under its flag and only there; bubbles
are where their motion says; shafts only add light; the surface shows from below; fins mix
with what lies behind them; fish darken the floor under them; one seed and time, one picture."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from aquarium.render.cameras import OrbitCamera, OrthoCamera
from aquarium.render.context import RenderTarget
from aquarium.render.features import SceneFeatures
from aquarium.render.scene import Lighting, Scene
from aquarium.render.scenery.layout import air_stone_position
from aquarium.render.water.bubbles import N_BUBBLES, bubble_constants
from aquarium.tank import DEFAULT_TANK
from aquarium.views import OrthoView

MINIMAL = SceneFeatures.minimal()
WATER_FLAGS = ("caustics", "shafts", "surface", "bubbles", "fish_detail")


def only(**flags) -> SceneFeatures:
    return dataclasses.replace(MINIMAL, **flags)


def one_fish(x=0.0, y=0.2, z=0.0, heading=0.0) -> np.ndarray:
    pose = np.zeros((1, 9))
    pose[0, :4] = x, y, z, heading
    return pose


def picture(scene, camera, features, poses=None, time_s=0.0, ids=False):
    """(H, W, 3) int RGB (and (H, W) IDs with ``ids``)."""
    scene.set_features(features)
    if poses is not None:
        scene.set_fish_looks(len(poses), seed=2)
    target = RenderTarget(scene.ctx, camera.size, ids=ids)
    try:
        scene.render(target, camera, poses, time_s=time_s)
        rgb = target.read_rgb().astype(int)
        return (rgb, target.read_ids()) if ids else rgb
    finally:
        target.release()


@pytest.fixture(scope="module")
def water_scene(gl_context):
    scene = Scene(gl_context, seed=3)
    yield scene
    scene.release()


def test_each_flag_draws_something_and_off_leaves_nothing_behind(water_scene):
    camera = OrbitCamera.fit_tank((320, 180))
    poses = one_fish()
    bare = picture(water_scene, camera, MINIMAL, poses, time_s=1.0)
    for flag in WATER_FLAGS:
        with_flag = picture(water_scene, camera, only(**{flag: True}), poses, time_s=1.0)
        assert np.any(with_flag != bare), flag
    picture(water_scene, camera, SceneFeatures.full(), poses, time_s=1.0)
    np.testing.assert_array_equal(picture(water_scene, camera, MINIMAL, poses, time_s=1.0), bare)
    # The bare tank has no clock.
    np.testing.assert_array_equal(picture(water_scene, camera, MINIMAL, poses, time_s=8.0), bare)


def test_one_seed_and_time_one_picture(gl_context):
    camera = OrbitCamera.fit_tank((320, 180))
    poses = one_fish()
    scenes = [Scene(gl_context, seed=seed, features=SceneFeatures.full()) for seed in (5, 5, 6)]
    try:
        first, again, other_seed = (picture(s, camera, SceneFeatures.full(), poses, 2.0)
                                    for s in scenes)
        later = picture(scenes[0], camera, SceneFeatures.full(), poses, 2.5)
    finally:
        for scene in scenes:
            scene.release()
    np.testing.assert_array_equal(first, again)
    assert np.any(first != other_seed)
    assert np.any(first != later)


def bubble_centres(seed: int, time_s: float) -> np.ndarray:
    """(N, 3) m: bubble.vert's motion, computed here from the seeded constants."""
    rng = np.random.default_rng([seed, 20261217])
    k = bubble_constants(N_BUBBLES, rng).astype(np.float64)
    source = air_stone_position(DEFAULT_TANK)
    rise = DEFAULT_TANK.upper[1] - source[1]
    along = np.mod(k[:, 0] + time_s * k[:, 1] / rise, 1.0)
    swing = k[:, 4] * time_s + k[:, 5]
    offset = np.stack([k[:, 6] * along + k[:, 2] * np.sin(swing), along * rise,
                       k[:, 7] * along + k[:, 2] * np.cos(1.3 * swing)], axis=1)
    return source + offset, along


def test_bubbles_rise_from_the_air_stone_where_their_motion_puts_them(water_scene):
    camera = OrthoCamera.fit_tank("front", (1280, 640))
    bare = picture(water_scene, camera, MINIMAL)
    hits = []
    for time_s in (0.0, 0.6):
        lit = picture(water_scene, camera, only(bubbles=True), time_s=time_s)
        changed = np.abs(lit - bare).sum(axis=-1)
        centres, along = bubble_centres(3, time_s)
        pixels = np.floor(camera.ortho.project(centres)).astype(int)
        visible = along < 0.9  # they fade out at the surface
        cols, rows = pixels[visible].T
        # A bubble's middle is clear but not invisible: about an eighth of its colour
        # over the water, some 10 grey levels; more than noise-free rounding could make.
        hits.append(changed[rows, cols] > 3)
        assert hits[-1].mean() > 0.9
        # Where no bubble (nor mote) is, nothing changed: most of the picture.
        assert (changed == 0).mean() > 0.97
    # They moved: the first time's places are mostly empty at the second.
    later = picture(water_scene, camera, only(bubbles=True), time_s=0.6)
    centres, along = bubble_centres(3, 0.0)
    cols, rows = np.floor(camera.ortho.project(centres[along < 0.9])).astype(int).T
    assert (np.abs(later - bare).sum(axis=-1)[rows, cols] > 3).mean() < 0.5


def test_shafts_only_add_light(water_scene):
    camera = OrbitCamera.fit_tank((320, 180))
    bare = picture(water_scene, camera, MINIMAL, time_s=1.0)
    lit = picture(water_scene, camera, only(shafts=True), time_s=1.0)
    assert np.all(lit >= bare)  # added (blend ONE, ONE): nothing darkens
    brighter = (lit - bare).max(axis=-1) > 2
    assert 0.02 < brighter.mean() < 0.5  # a few bands, not a wash over the picture
    # With them the water's own colour brightens towards the surface (the same light,
    # scattered): more near the top of the tank than near the floor.
    gain = (lit - bare).sum(axis=-1)
    assert gain[:60].mean() > gain[120:].mean() + 1.0


def test_the_surface_shows_from_below_only(water_scene):
    above = OrthoCamera.fit_tank("top", (320, 160))
    np.testing.assert_array_equal(picture(water_scene, above, only(surface=True), time_s=1.0),
                                  picture(water_scene, above, MINIMAL, time_s=1.0))
    low = OrbitCamera((320, 180), pitch=-0.12, distance=0.7)
    bare = picture(water_scene, low, MINIMAL, time_s=1.0)
    lit = picture(water_scene, low, only(surface=True), time_s=1.0)
    changed = np.any(lit != bare, axis=-1)
    rows = np.nonzero(changed)[0]
    assert len(rows) > 0.05 * changed.size and rows.mean() < 60  # the top of the picture
    # Straight up it is Snell's window onto the bright room; at a grazing angle it mirrors
    # the dark water.
    up = OrbitCamera((64, 64), pitch=-1.5, distance=1.0)
    window = picture(water_scene, up, only(surface=True), time_s=1.0)[24:40, 24:40].mean()
    grazing = lit[changed].mean()
    assert window > grazing + 30


def fin_alphas(gl_context, features: SceneFeatures) -> tuple[np.ndarray, float]:
    """The opacity of every fin pixel that has only the background behind it, from one fish
    drawn above the tank over two background colours (A = a F + (1 - a) B), and the fish's
    fin opacity."""
    view = OrthoView("front", (320, 160), (0.0, 0.8), 1300.0)
    camera = OrthoCamera(view)
    pictures = []
    for grey in (0.0, 0.8):
        scene = Scene(gl_context, lighting=Lighting(background=(grey, grey, grey)),
                      features=features)
        try:
            pictures.append(picture(scene, camera, features, one_fish(y=0.8), ids=True))
            opacity = float(scene.fish.appearance.fin[0, 3])
        finally:
            scene.release()
    (dark, ids), (light, _) = pictures
    fins = (ids > 0) & np.any(dark != light, axis=-1)
    assert np.all(dark[ids == 0] == 0) and np.all(light[ids == 0] == 204)
    alpha = 1.0 - (light - dark)[fins] / 204.0  # (n, 3)
    # One opacity per pixel: the three channels agree (to the bytes' rounding).
    assert np.abs(alpha - alpha.mean(axis=1, keepdims=True)).max() < 2.5 / 204
    return alpha.mean(axis=1), opacity


@pytest.mark.parametrize("detail", [False, True])
def test_fins_mix_with_what_lies_behind_them(gl_context, detail):
    alpha, _ = fin_alphas(gl_context, only(fish_detail=detail))
    assert len(alpha) > 200
    # Neither the background alone nor the fin alone: both colours, mixed. (Detailed fins
    # fade out to clear water over the outer part of their height: the rest of them.)
    assert alpha.max() < 0.95
    assert np.mean((alpha > 0.05) & (alpha < 0.95)) > 0.8


def test_detailed_fins_have_rays_and_soft_edges(gl_context):
    plain, opacity = fin_alphas(gl_context, MINIMAL)
    detailed, _ = fin_alphas(gl_context, only(fish_detail=True))
    # Plain fins have the fish's one opacity a; where k fins overlap, 1 - (1 - a)^k.
    layers = 1.0 - (1.0 - opacity) ** np.arange(1, 4)
    assert np.abs(plain[:, None] - layers).min(axis=1).max() < 0.01
    # Rays and soft edges spread it, and the soft edges reach nearly clear water.
    assert np.abs(detailed[:, None] - layers).min(axis=1).mean() > 0.03
    assert detailed.std() > 0.1
    assert np.quantile(detailed, 0.05) < 0.1 * opacity


def shadow_darkening(scene, height: float) -> tuple[np.ndarray, OrthoCamera]:
    camera = OrthoCamera.fit_tank("top", (640, 320))
    poses = one_fish(y=height)
    plain, ids = picture(scene, camera, MINIMAL, poses, ids=True)
    shaded, ids_detail = picture(scene, camera, only(fish_detail=True), poses, ids=True)
    floor = (ids == 0) & (ids_detail == 0)
    return np.where(floor, (plain - shaded).sum(axis=-1), 0), camera


def test_fish_darken_the_floor_under_them_softer_when_higher(water_scene):
    low, camera = shadow_darkening(water_scene, 0.03)
    high, _ = shadow_darkening(water_scene, 0.09)
    assert low.min() >= 0 and high.min() >= 0  # a shadow only darkens
    # Where: under the fish's middle (snout to tail base, straight fish facing +x: 1.5/7 L
    # behind G), cast along the light onto the floor.
    light = np.array([0.25, 1.0, 0.30]) / np.linalg.norm([0.25, 1.0, 0.30])
    middle = np.array([-1.5 / 7 * 0.2, 0.03, 0.0])
    on_floor = middle - light * middle[1] / light[1]
    rows, cols = np.nonzero(low)
    weights = low[rows, cols]
    centroid = np.array([np.average(cols, weights=weights), np.average(rows, weights=weights)])
    expected = camera.ortho.project(on_floor)
    # The body hides part of the shadow from above, pulling the seen centroid away from it.
    assert np.linalg.norm(centroid - expected) / camera.ortho.pixels_per_metre < 0.02
    # Higher up: fainter and spread wider; 0.6 body lengths (0.12 m) up, none.
    assert 0 < high.max() < 0.6 * low.max()
    assert np.count_nonzero(high > 1) > np.count_nonzero(low > 1)
    none, _ = shadow_darkening(water_scene, 0.13)
    assert not none.any()

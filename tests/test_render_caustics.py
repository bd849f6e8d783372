"""Caustics: a seamless pattern of mean 1, drawn on the floor where its CPU twin says, moving
with the clock, and leaving the empty tank's brightness where it was."""

from __future__ import annotations

import numpy as np
import pytest

from aquarium.render.cameras import OrbitCamera, OrthoCamera
from aquarium.render.context import RenderTarget
from aquarium.render.features import SceneFeatures
from aquarium.render.scene import Lighting, Scene
from aquarium.render.water.caustics import (
    FLOOR_STRENGTH,
    LAYER_TILES_M,
    TILE_PX,
    CausticLayers,
    caustic_light,
    caustic_tile,
)

# Wide enough that both layers are magnified (more pixels than texels per metre), so the GPU
# samples level 0 as the CPU twin does.
SIZE = (1280, 640)


def test_the_tile_is_seamless_with_mean_one():
    tile = caustic_tile(size=64, oversample=2, ripple_px=4.0)
    assert tile.mean() == pytest.approx(1.0)
    assert tile.std() > 0.3  # bright lines and dark cells, not a flat wash
    # Across the wrap the steps are no larger than inside the tile.
    inside = np.abs(np.diff(tile, axis=1)).max()
    assert np.abs(tile[:, 0] - tile[:, -1]).max() <= inside
    assert np.abs(tile[0] - tile[-1]).max() <= np.abs(np.diff(tile, axis=0)).max()


def test_the_gain_makes_two_independent_samples_average_one():
    layers = CausticLayers.make()
    a = layers.texels.astype(np.float64) / 255.0
    assert layers.gain * a.mean() * a.mean() == pytest.approx(1.0)
    # Over the tank the two layers' scales differ (0.43 vs 0.31 m), so they are close to
    # independent: the product averaged over the floor is within 2 % of 1.
    x, z = np.meshgrid(np.linspace(-0.45, 0.45, 400), np.linspace(-0.225, 0.225, 200))
    floor = np.stack([x, np.zeros_like(x), z], axis=-1)
    light = np.array([0.25, 1.0, 0.30]) / np.linalg.norm([0.25, 1.0, 0.30])
    for time_s in (0.0, 7.0, 30.0):
        factor = caustic_light(layers, floor, light, 0.45, time_s, 1.0)
        assert abs(factor.mean() - 1.0) < 0.02


def floor_points(camera: OrthoCamera) -> np.ndarray:
    """World points (H, W, 3) on the floor at the top camera's pixel centres."""
    view = camera.ortho
    w, h = view.size
    cols, rows = np.meshgrid(np.arange(w) + 0.5, np.arange(h) + 0.5)
    matrix, offset = view.affine
    x = (cols - offset[0]) / matrix[0, 0]
    z = (rows - offset[1]) / matrix[1, 2]
    return np.stack([x, np.zeros_like(x), z], axis=-1)


def water_added_from_above(lighting: Lighting, depth_m: float) -> np.ndarray:
    """The light the water adds in front of the floor seen straight down through the surface
    (lighting.glsl's water_view: Beer-Lambert and a Fresnel of 0.02 at normal incidence)."""
    transmitted = np.exp(-lighting.extinction_per_m * depth_m)
    fresnel = 0.02
    added = np.asarray(lighting.water_colour) * (1.0 - transmitted)
    return 255 * (added * (1 - fresnel) + np.array([0.55, 0.68, 0.72]) * fresnel)


@pytest.fixture(scope="module")
def empty_tank(gl_context):
    scene = Scene(gl_context)
    camera = OrthoCamera.fit_tank("top", SIZE)
    target = RenderTarget(gl_context, SIZE)

    def picture(caustics: bool, time_s: float) -> np.ndarray:
        scene.set_features(SceneFeatures(**{**SceneFeatures.minimal().__dict__,
                                            "caustics": caustics}))
        scene.render(target, camera, time_s=time_s)
        return target.read_rgb().astype(np.float64)

    yield scene, camera, picture
    target.release()
    scene.release()


def predicted_floor(scene: Scene, camera: OrthoCamera, plain: np.ndarray, time_s: float):
    """The floor with caustics from the picture without them: the water in front stays, and
    the floor's light ambient + direct becomes (ambient + direct) (1 + (c - 1) s), s the
    direct light's share of the luminance (lighting.glsl's direct_share), c from the CPU
    twin. Also returns the mask of floor pixels and c."""
    lit, tank = scene.lighting, scene.tank
    light = np.asarray(lit.light_direction) / np.linalg.norm(lit.light_direction)
    points = floor_points(camera)
    c = caustic_light(scene.water.caustics.layers, points, light, tank.upper[1], time_s,
                      FLOOR_STRENGTH)
    ambient = np.asarray(lit.ambient_top)  # the floor faces up
    direct = light[1] * np.asarray(lit.light_colour)
    water = water_added_from_above(lit, tank.height)
    luminance = np.array([0.2126, 0.7152, 0.0722])
    share = direct @ luminance / ((direct + ambient) @ luminance)
    gain = (1.0 + (c - 1.0) * share)[..., None]
    inside = (np.abs(points[..., 0]) < tank.width / 2 - 0.005) & (
        np.abs(points[..., 2]) < tank.depth / 2 - 0.005)
    return water + (plain - water) * gain, inside, c


def test_caustics_lie_where_the_cpu_twin_puts_them_and_move(empty_tank):
    scene, camera, picture = empty_tank
    plain = picture(False, 0.0)
    for time_s in (0.0, 4.0):
        lit = picture(True, time_s)
        predicted, inside, _ = predicted_floor(scene, camera, plain, time_s)
        error = np.abs(lit - predicted)[inside]
        # Both pictures are rounded to bytes (±0.5 each, the plain one's error amplified by
        # the caustic gain, at most ~2.4) and the GPU's bilinear weights have 8 bits: on
        # average well under a grey level.
        assert error.mean() < 1.0
        assert np.quantile(error, 0.99) < 4.0
    # The clock moves them: after 4 s the layers have drifted ~10 cm, several cells.
    first, later = picture(True, 0.0), picture(True, 4.0)
    _, inside, c0 = predicted_floor(scene, camera, plain, 0.0)
    _, _, c4 = predicted_floor(scene, camera, plain, 4.0)
    moved = np.abs(first - later).mean(axis=-1)[inside]
    assert moved.mean() > 3.0
    assert np.corrcoef(c0[inside], c4[inside])[0, 1] < 0.3


def test_caustics_keep_the_empty_tanks_brightness(empty_tank):
    scene, camera, picture = empty_tank
    plain = picture(False, 0.0)
    for time_s in (0.0, 2.5, 11.0):
        lit = picture(True, time_s)
        ratio = lit.mean() / plain.mean()
        # Caustics move direct light about, with mean factor E[c] over the floor; the floor
        # is lit by ambient + direct, so the picture's brightness changes by at most
        # E[c] - 1 (less, for the ambient and the water's own light), within +-2 % of 1
        # (the layers' independence, test above).
        _, inside, c = predicted_floor(scene, camera, plain, time_s)
        expected = c[inside].mean()
        assert min(1.0, expected) - 0.005 <= ratio <= max(1.0, expected) + 0.005
        assert abs(ratio - 1.0) < 0.02


def test_one_time_one_picture_and_caustics_off_is_the_bare_tank(empty_tank):
    scene, camera, picture = empty_tank
    np.testing.assert_array_equal(picture(True, 3.0), picture(True, 3.0))
    # Without caustics the clock changes nothing.
    np.testing.assert_array_equal(picture(False, 0.0), picture(False, 9.0))
    assert TILE_PX / min(LAYER_TILES_M) < camera.ortho.pixels_per_metre  # level 0, as assumed


def test_a_still_camera_keeps_the_tank_but_the_caustics_move_on(gl_context):
    """The cached tank of a still camera leaves the floor out; the floor is drawn onto it
    once per caustic step (15 a second) and kept: every picture is that of a fresh draw at
    its time."""
    features = SceneFeatures(**{**SceneFeatures.minimal().__dict__, "caustics": True})
    camera = OrbitCamera.fit_tank((320, 180))
    still, fresh = Scene(gl_context, features=features), Scene(gl_context, features=features)
    target = RenderTarget(gl_context, camera.size)
    try:
        pictures = []
        # A first frame, the camera still (the tank kept), then cached frames: a new step,
        # the same step, a new step.
        for time_s in (0.0, 1.0, 2.0, 2.03, 3.0):
            still.render(target, camera, time_s=time_s)
            pictures.append(target.read_rgb().copy())
            assert (still._background.key is not None) == (time_s >= 1.0)
            fresh.invalidate_background()
            fresh._last_key = None  # a first frame: everything drawn
            fresh.render(target, camera, time_s=time_s)
            np.testing.assert_array_equal(pictures[-1], target.read_rgb())
        np.testing.assert_array_equal(pictures[2], pictures[3])  # one step, one picture
        assert np.any(pictures[3] != pictures[4])  # the cached frames still move
    finally:
        target.release()
        still.release()
        fresh.release()

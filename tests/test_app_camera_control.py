"""The window's camera control, driven without a window."""

from __future__ import annotations

import math

import numpy as np
import pytest

from aquarium.app.camera_control import ORBIT_RADIANS_PER_PIXEL, PITCH_LIMIT, CameraControl
from aquarium.render.cameras import OrbitCamera
from aquarium.views import OrthoView

SIZE = (640, 360)


@pytest.mark.parametrize("mode", ["top", "front"])
def test_unzoomed_orthographic_views_map_pixels_as_aquarium_render_does(mode):
    control = CameraControl(mode=mode)
    camera = control.camera(SIZE)
    expected = OrthoView.fit_tank(mode, SIZE, control.tank)
    assert camera.ortho == expected
    points = np.array([[0.3, 0.1, -0.2], [-0.41, 0.4, 0.2]])
    np.testing.assert_allclose(camera.project(points), expected.project(points), atol=1e-9)


def test_perspective_starts_fitted_and_resets_after_a_drag():
    control = CameraControl()
    camera = control.camera(SIZE)
    fitted = OrbitCamera.fit_tank(SIZE, control.tank)
    np.testing.assert_allclose(camera.view_projection, fitted.view_projection, atol=1e-12)
    control.begin_drag("orbit", 100, 100)
    control.drag_to(160, 80, SIZE)
    control.end_drag()
    assert not np.allclose(control.camera(SIZE).view_projection, fitted.view_projection)
    control.reset(SIZE)
    np.testing.assert_allclose(control.camera(SIZE).view_projection, fitted.view_projection,
                               atol=1e-12)


def test_a_drag_applies_press_to_now_deltas_however_it_is_cut():
    one, many = CameraControl(), CameraControl()
    for control in (one, many):
        control.camera(SIZE)
        control.begin_drag("orbit", 200, 200)
    one.drag_to(290, 170, SIZE)
    for x, y in zip(np.linspace(200, 290, 17), np.linspace(200, 170, 17), strict=True):
        many.drag_to(x, y, SIZE)
    assert (one.yaw, one.pitch) == pytest.approx((many.yaw, many.pitch), abs=1e-12)
    yaw0 = OrbitCamera.fit_tank(SIZE, one.tank).yaw
    assert one.yaw == pytest.approx(yaw0 - 90 * ORBIT_RADIANS_PER_PIXEL)


def test_orbit_pitch_stops_short_of_the_poles():
    control = CameraControl()
    control.camera(SIZE)
    control.begin_drag("orbit", 0, 0)
    control.drag_to(0, 10_000, SIZE)
    assert control.pitch == pytest.approx(PITCH_LIMIT)
    assert math.isfinite(control.camera(SIZE).view_projection.sum())


def test_perspective_pan_moves_the_target_across_the_view():
    control = CameraControl()
    camera = control.camera(SIZE)
    right = camera.view[0, :3]
    target = control.target.copy()
    control.begin_drag("pan", 300, 200)
    control.drag_to(250, 200, SIZE)  # dragging left moves the view right
    moved = control.target - target
    assert moved @ right > 0
    assert np.linalg.norm(moved - (moved @ right) * right) < 1e-9


@pytest.mark.parametrize("mode", ["top", "front"])
def test_orthographic_pan_keeps_the_grabbed_point_under_the_cursor(mode):
    control = CameraControl(mode=mode)
    before = control.camera(SIZE)
    point = before.ray((200.0, 150.0))[0]
    control.begin_drag("orbit", 200, 150)  # an orbit drag pans in the flat views
    control.drag_to(260, 110, SIZE)
    after = control.camera(SIZE)
    np.testing.assert_allclose(after.project(point), [260, 110], atol=1e-9)


@pytest.mark.parametrize("mode", ["top", "front"])
def test_orthographic_zoom_keeps_the_point_under_the_cursor(mode):
    control = CameraControl(mode=mode)
    point = control.camera(SIZE).ray((123.0, 77.0))[0]
    control.zoom_by(3, 123.0, 77.0, SIZE)
    camera = control.camera(SIZE)
    assert camera.ortho.pixels_per_metre == pytest.approx(
        OrthoView.fit_tank(mode, SIZE, control.tank).pixels_per_metre * 1.12**3)
    np.testing.assert_allclose(camera.project(point), [123.0, 77.0], atol=1e-9)


def test_wheel_brings_the_perspective_camera_closer():
    control = CameraControl()
    control.camera(SIZE)
    distance = control.distance
    control.zoom_by(2, 0, 0, SIZE)
    assert control.distance == pytest.approx(distance / 1.12**2)


def test_a_panel_inset_centres_the_perspective_view_beside_it():
    # With the left 200 pixels covered, the window shows the picture of a camera fitted to the
    # 440-pixel-wide rest, 200 pixels to the right: every point projects 200 pixels right of
    # where that narrower camera puts it, and the ray through a pixel is the same ray.
    inset = 200
    control = CameraControl(inset_left=inset)
    camera = control.camera(SIZE)
    narrow = OrbitCamera.fit_tank((SIZE[0] - inset, SIZE[1]), control.tank)
    points = np.array([[0.45, 0.0, 0.225], [-0.45, 0.45, -0.225], [0.1, 0.2, 0.0]])
    np.testing.assert_allclose(camera.project(points),
                               narrow.project(points) + [inset, 0.0], atol=1e-6)
    for origin_a, origin_b in zip(camera.ray((300.0, 100.0)), narrow.ray((100.0, 100.0)),
                                  strict=True):
        np.testing.assert_allclose(origin_a, origin_b, atol=1e-9)
    # The orthographic views ignore the inset: their mapping stays aquarium render's.
    control.set_mode("top")
    assert control.camera(SIZE).ortho == OrthoView.fit_tank("top", SIZE, control.tank)


@pytest.mark.parametrize("mode", ["perspective", "top", "front"])
def test_the_view_key_changes_exactly_when_the_camera_does(mode):
    size = (640, 360)
    control = CameraControl(mode=mode)
    control.camera(size)  # fits the perspective view
    key, matrix = control.view_key(), control.camera(size).view_projection.copy()
    assert control.view_key() == key  # asking again changes nothing
    control.zoom_by(1.0, 320, 180, size)
    assert control.view_key() != key
    assert not np.array_equal(control.camera(size).view_projection, matrix)
    control.zoom_by(-1.0, 320, 180, size)
    if mode == "perspective":
        control.orbit(0.1)
        assert control.view_key() != key
        control.inset_left = 200  # the panel's inset shifts the lens
        assert control.view_key() != key

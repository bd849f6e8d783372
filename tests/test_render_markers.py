"""Markers and cameras: a cube at a known point lands where the camera projection says."""

from __future__ import annotations

import numpy as np
import pytest

from aquarium.render.cameras import OrbitCamera, OrthoCamera
from aquarium.render.context import RenderTarget
from aquarium.views import OrthoView


def marker_pixels(ctx, scene, camera, draw) -> np.ndarray:
    """(H, W) bool: pixels that change when ``draw(scene.markers)`` runs after the scene."""
    target = RenderTarget(ctx, camera.size)
    try:
        scene.render(target, camera)
        before = target.read_rgb()
        scene.render(target, camera)
        draw(scene.markers)
        after = target.read_rgb()
    finally:
        target.release()
    return np.any(before != after, axis=-1)


CAMERAS = {
    "top": lambda: OrthoCamera(OrthoView("top", (400, 300), (0.0, 0.0), 800.0)),
    "front": lambda: OrthoCamera(OrthoView("front", (400, 300), (0.0, 0.2), 800.0)),
    "perspective": lambda: OrbitCamera.fit_tank((400, 300)),
    "perspective high": lambda: OrbitCamera.fit_tank((400, 300), yaw=-0.7, pitch=0.9),
}


@pytest.mark.parametrize("name", CAMERAS)
def test_cube_lands_on_the_projected_pixel(ctx, scene, name):
    camera = CAMERAS[name]()
    point = np.array([0.12, 0.31, -0.07])
    changed = marker_pixels(
        ctx, scene, camera, lambda m: m.draw_cubes(point[None], (1.0, 0.0, 1.0, 1.0), 0.02)
    )
    rows, cols = np.nonzero(changed)
    assert len(rows) > 20
    expected_col, expected_row = camera.project(point)
    # Pixel centres are at +0.5: the centroid of the covered pixels is the projected centre.
    assert abs(cols.mean() + 0.5 - expected_col) < 0.75
    assert abs(rows.mean() + 0.5 - expected_row) < 0.75


def test_cube_size_matches_the_orthographic_scale(ctx, scene):
    camera = CAMERAS["top"]()
    changed = marker_pixels(
        ctx, scene, camera, lambda m: m.draw_cubes([[0.0, 0.2, 0.0]], (1, 1, 0, 1), 0.025)
    )
    rows, cols = np.nonzero(changed)
    side = 0.025 * 800.0  # 20 px
    assert abs((cols.max() - cols.min() + 1) - side) <= 1
    assert abs((rows.max() - rows.min() + 1) - side) <= 1


def test_trail_passes_through_its_points(ctx, scene):
    camera = CAMERAS["front"]()
    points = np.array([[-0.15, 0.10, 0.0], [0.0, 0.30, 0.0], [0.15, 0.12, 0.0]])
    changed = marker_pixels(ctx, scene, camera,
                            lambda m: m.draw_polyline(points, (1.0, 1.0, 0.2, 1.0)))
    for a, b in zip(points[:-1], points[1:], strict=True):
        for t in np.linspace(0.1, 0.9, 9):
            col, row = camera.project(a + t * (b - a))
            r, c = int(row), int(col)
            assert changed[r - 1 : r + 2, c - 1 : c + 2].any()
    # And nowhere far from the polyline: the changed pixels are within 2 px of a segment.
    rows, cols = np.nonzero(changed)
    pixels = np.stack([cols + 0.5, rows + 0.5], axis=1)
    ends = camera.project(points)
    distance = np.full(len(pixels), np.inf)
    for a, b in zip(ends[:-1], ends[1:], strict=True):
        t = np.clip((pixels - a) @ (b - a) / np.dot(b - a, b - a), 0, 1)
        distance = np.minimum(distance, np.linalg.norm(pixels - (a + t[:, None] * (b - a)), axis=1))
    assert distance.max() < 2.0


def test_orthographic_camera_projects_like_its_view():
    rng = np.random.default_rng(3)
    points = rng.uniform([-0.45, 0.0, -0.225], [0.45, 0.45, 0.225], (50, 3))
    for name in ("top", "front"):
        view = OrthoView.fit_tank(name, (640, 360), OrthoCamera.fit_tank(name, (8, 8)).tank)
        camera = OrthoCamera(view)
        assert np.allclose(camera.project(points), view.project(points), atol=1e-9)


def test_orbit_camera_shows_the_whole_tank_centred():
    camera = OrbitCamera.fit_tank((1280, 720))
    corners = np.array([[x, y, z] for x in (-0.45, 0.45) for y in (0.0, 0.45)
                        for z in (-0.225, 0.225)])
    pixels = camera.project(corners)
    assert np.all(pixels >= 0) and np.all(pixels <= [1280, 720])
    middle = (pixels.max(axis=0) + pixels.min(axis=0)) / 2
    assert np.allclose(middle, [640, 360], atol=8)
    # Independent check of the projection: the target sits at the image centre, and a point
    # one metre along the camera's right at the target's depth lands at f / aspect * 0.5 * w.
    assert np.allclose(camera.project(np.asarray(camera.target)), [640, 360], atol=1e-6)
    right = camera.view[0, :3]
    f = 1 / np.tan(camera.fov_y / 2)
    col, _ = camera.project(np.asarray(camera.target) + 0.1 * right)
    assert np.isclose(col - 640, 0.1 / camera.distance * f * 360, rtol=1e-9)


def test_spheres_outside_the_frustum_are_not_visible():
    camera = OrbitCamera.fit_tank((640, 360))
    centres = np.array([camera.target, camera.position + 0.001, camera.position - 100.0])
    visible = camera.spheres_visible(centres, np.array([0.1, 0.0001, 0.1]))
    assert visible.tolist() == [True, False, False]


def test_grid_lines_are_drawn_only_near_their_segments(ctx, scene):
    camera = CAMERAS["top"]()
    segments = np.array([[[-0.2, 0.2, -0.1], [0.2, 0.2, -0.1]],
                         [[0.05, 0.2, -0.15], [0.05, 0.2, 0.15]]])
    changed = marker_pixels(ctx, scene, camera,
                            lambda m: m.draw_lines(segments, (1.0, 1.0, 1.0, 0.5)))
    for a, b in segments:
        for t in np.linspace(0.05, 0.95, 10):
            col, row = camera.project(a + t * (b - a))
            assert changed[int(row) - 1 : int(row) + 2, int(col) - 1 : int(col) + 2].any()
    # Separate segments, not a strip: nothing is drawn on the chord joining them.
    col, row = camera.project((segments[0, 1] + segments[1, 0]) / 2)
    assert not changed[int(row) - 2 : int(row) + 3, int(col) - 2 : int(col) + 3].any()


@pytest.mark.parametrize("name", CAMERAS)
def test_the_ray_through_a_pixel_projects_back_onto_it(name):
    camera = CAMERAS[name]()
    for pixel in ((13.25, 7.5), (200.0, 150.0), (391.0, 288.75)):
        origin, direction = camera.ray(pixel)
        assert np.linalg.norm(direction) == pytest.approx(1.0)
        for distance in (0.3, 1.1):
            np.testing.assert_allclose(camera.project(origin + distance * direction), pixel,
                                       atol=1e-6)
        # The ray points into the view: farther along it is deeper.
        assert camera.view_depth(origin + direction) > camera.view_depth(origin)


def test_the_top_ray_falls_straight_down_through_the_view_mapping():
    view = OrthoView("top", (400, 300), (0.0, 0.0), 800.0)
    origin, direction = OrthoCamera(view).ray((250.0, 90.0))
    np.testing.assert_allclose(direction, [0.0, -1.0, 0.0], atol=1e-12)
    # col 250 of 400 at 800 px/m: x = 50 / 800; row 90 of 300: z = -60 / 800.
    np.testing.assert_allclose(origin[[0, 2]], [50 / 800, -60 / 800], atol=1e-12)

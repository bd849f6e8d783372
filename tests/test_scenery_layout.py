"""The scenery's layout and meshes: inside the tank, in their bands, held by their keep-out
boxes, the same for the same seed."""

import numpy as np
import pytest

from aquarium.render.scenery.layout import (
    AIR_STONE_HEIGHT_M,
    air_stone_position,
    back_band_depth,
    floor_band_height,
    keep_out_boxes,
    scenery_layout,
)
from aquarium.render.scenery.meshes import (
    air_stone_mesh,
    driftwood_mesh,
    icosphere,
    rock_mesh,
    scenery_mesh,
    sine_noise,
    tube_mesh,
)
from aquarium.tank import DEFAULT_TANK, Tank

TANKS = (DEFAULT_TANK, Tank(0.6, 0.3, 0.3), Tank(1.2, 0.5, 0.5))


def test_air_stone_lies_on_the_floor_inside_the_tank_near_the_back():
    for tank in TANKS:
        p = air_stone_position(tank)
        assert p.shape == (3,)
        assert tank.contains(p)
        assert p[1] == AIR_STONE_HEIGHT_M  # its top face, on the floor (y = 0)
        assert p[2] < tank.centre[2]  # the back half (the back glass is at -z)


def _inside(points, lower, upper, tol=1e-9):
    return np.all((points >= lower - tol) & (points <= upper + tol), axis=-1)


@pytest.mark.parametrize("tank", TANKS)
def test_hard_scenery_is_inside_the_tank_and_below_the_floor_band(tank):
    layout = scenery_layout(tank, seed=4)
    mesh = scenery_mesh(layout)
    drawn = mesh.positions[np.unique(mesh.triangles)]
    # Rocks sink into the gravel (y < 0, hidden by the floor); the rest is in the water.
    lower = tank.lower - [0.0, 1.0, 0.0]
    assert _inside(drawn, lower, tank.upper).all()
    assert drawn[:, 1].max() <= floor_band_height(tank) + 1e-9


@pytest.mark.parametrize("tank", TANKS)
def test_leaves_stay_in_the_tank_and_tall_ones_by_the_back_glass(tank):
    plants = scenery_layout(tank, seed=4).plants
    bounds = plants.bounds(tank)
    assert _inside(bounds.reshape(-1, 3), tank.lower, tank.upper).all()
    # The bounds are the tank-clipped reach: unclipped they would hold the base and tip.
    assert np.all(bounds[:, 1, 1] == plants.base[:, 1] + plants.height)
    tall = plants.height > floor_band_height(tank)
    assert tall.sum() >= 10 and (~tall).sum() >= 10
    assert np.all(bounds[tall, 1, 2] <= tank.lower[2] + back_band_depth(tank) + 1e-9)


def test_every_mesh_lies_in_its_keep_out_box():
    layout = scenery_layout(DEFAULT_TANK, seed=2)
    boxes = keep_out_boxes(layout)
    meshes = [*(rock_mesh(r) for r in layout.rocks)]
    wood = driftwood_mesh(layout.driftwood)
    stone = air_stone_mesh(layout.air_stone)
    n_rocks = len(layout.rocks)
    assert len(boxes) == n_rocks + 2 + 1 + len(layout.plants)
    for mesh, box in zip(meshes, boxes[:n_rocks], strict=True):
        above = mesh.positions[mesh.positions[:, 1] >= 0]
        assert _inside(above, box[0], box[1]).all()
    wood_boxes = boxes[n_rocks:n_rocks + 2]
    above = wood.positions[wood.positions[:, 1] >= 0]  # the boxes end at the gravel
    in_wood = _inside(above[:, None], wood_boxes[:, 0], wood_boxes[:, 1]).any(axis=1)
    assert in_wood.all()
    assert _inside(stone.positions, boxes[n_rocks + 2, 0], boxes[n_rocks + 2, 1]).all()


def test_the_layout_is_a_function_of_tank_and_seed():
    a, b = scenery_layout(DEFAULT_TANK, 7), scenery_layout(DEFAULT_TANK, 7)
    c = scenery_layout(DEFAULT_TANK, 8)
    np.testing.assert_array_equal(scenery_mesh(a).positions, scenery_mesh(b).positions)
    np.testing.assert_array_equal(a.plants.base, b.plants.base)
    np.testing.assert_array_equal(keep_out_boxes(a), keep_out_boxes(b))
    assert not np.array_equal(scenery_mesh(a).positions, scenery_mesh(c).positions)


def test_icosphere_is_closed_and_wound_outwards():
    points, faces = icosphere(2)
    assert faces.shape == (320, 3)
    np.testing.assert_allclose(np.linalg.norm(points, axis=1), 1.0)
    a, b, c = (points[faces[:, i]] for i in range(3))
    assert np.all(np.einsum("ij,ij->i", np.cross(b - a, c - a), a + b + c) > 0)
    # Closed: every edge is shared by exactly two faces, once in each direction.
    edges = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    assert len({tuple(e) for e in edges}) == len(edges)
    assert {tuple(e) for e in edges} == {tuple(e[::-1]) for e in edges}


def test_rock_noise_is_bounded_and_normals_face_outwards():
    points, _ = icosphere(3)
    noise = sine_noise(points, seed=5)
    assert np.abs(noise).max() <= 1.0 and noise.std() > 0.1
    for rock in scenery_layout(DEFAULT_TANK, seed=5).rocks:
        mesh = rock_mesh(rock)
        outward = np.einsum("ij,ij->i", mesh.normals, mesh.positions - rock.centre)
        assert np.all(outward > 0)
        np.testing.assert_allclose(np.linalg.norm(mesh.normals, axis=1), 1.0)


def test_driftwood_sides_are_wound_outwards_and_its_ends_closed():
    wood = scenery_layout(DEFAULT_TANK, seed=1).driftwood
    sides = 9
    mesh = tube_mesh(wood.path, wood.radius, sides, seed=3)
    p, t = mesh.positions, mesh.triangles
    a, b, c = (p[t[:, i]] for i in range(3))
    face = np.cross(b - a, c - a)
    centre = (a + b + c) / 3
    n = len(wood.path)
    side = slice(0, 2 * sides * (n - 1))  # then the two end caps, a fan each
    nearest = wood.path[np.argmin(np.linalg.norm(centre[side, None] - wood.path[None], axis=2),
                                  axis=1)]
    assert np.all(np.einsum("ij,ij->i", face[side], centre[side] - nearest) > 0)
    start, end = face[side.stop:side.stop + sides], face[side.stop + sides:]
    assert np.all(start @ (wood.path[0] - wood.path[1]) > 0)
    assert np.all(end @ (wood.path[-1] - wood.path[-2]) > 0)

"""Fins: linear in the control net, double-sided, shaped and attached where a carp has them, the
caudal fin rigid on the tail link, the paired fins rigid on their link and mirror images."""

from __future__ import annotations

import numpy as np
import pytest

from aquarium.body import FishModel, joint_positions
from aquarium.body.fins import fin_arrays, zipped_strip
from aquarium.body.mesh import PART_FIN
from aquarium.body.skeleton import link_angles, link_directions
from aquarium.pose import body_rotation

PAIRS = (("pectoral_left", "pectoral_right"), ("pelvic_left", "pelvic_right"))


@pytest.fixture(scope="module")
def model() -> FishModel:
    return FishModel()


@pytest.fixture(scope="module")
def rest(model):
    """Positions (V, 3) of mesh 0 for the straight fish at the origin."""
    return model.mesh(0).evaluate(model.control_nets(np.zeros((1, 9)))[0])[0]


def _fin_vertices(mesh):
    return np.flatnonzero(mesh.part == PART_FIN)


def _rows(model, name: str, level: int = 0) -> np.ndarray:
    """Mesh rows of fin ``name`` at ``level`` (both sides)."""
    mesh = model.mesh(level)
    arrays = fin_arrays(model.net, model.fins, model.level_specs[level][2])
    fins = _fin_vertices(mesh)
    assert len(fins) == len(arrays.owner)
    number = [fin.name for fin in model.fins].index(name)
    return fins[arrays.owner == number]


def _edges(model, positions, name: str, level: int = 0):
    """Base and outer polylines (n, 3) of fin ``name``, in order of the fin parameter."""
    mesh = model.mesh(level)
    rows = _rows(model, name, level)
    rows = rows[: len(rows) // 2]  # one side; the other repeats the points
    uv = mesh.uv[rows]
    base = rows[uv[:, 1] == 0]
    outer = rows[uv[:, 1] == 1]
    base, outer = (rows[np.argsort(mesh.uv[rows, 0])] for rows in (base, outer))
    return positions[base], positions[outer]


def _cross2(a, b):
    """z of the cross product of 2-d vectors (..., 2)."""
    return a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]


def test_fin_weights_are_affine_and_tangents_are_vectors(model):
    for mesh in model.levels:
        fins = _fin_vertices(mesh)
        np.testing.assert_allclose(mesh.weights[fins].sum(axis=1), 1.0, atol=1e-6)
        np.testing.assert_allclose(mesh.weights_du[fins].sum(axis=1), 0.0, atol=1e-3)
        np.testing.assert_allclose(mesh.weights_dv[fins].sum(axis=1), 0.0, atol=1e-3)
        # Two ring frames of 4 points: the renderer's fin vertices carry 8 terms.
        for weights in (mesh.weights, mesh.weights_du, mesh.weights_dv):
            assert not np.any(weights[fins, 8:])


def test_every_fin_triangle_has_a_reversed_twin_with_the_opposite_normal(model, rng):
    mesh = model.mesh(0)
    pose = np.zeros((1, 9))
    pose[0, 5:] = np.radians(rng.uniform(-20, 20, 4))
    positions, normals = mesh.evaluate(model.control_nets(pose)[0])
    fin_triangles = mesh.triangles[mesh.part[mesh.triangles[:, 0]] == PART_FIN].astype(np.int64)
    corners = positions[fin_triangles]
    face = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    keys = {}
    for t, tri in enumerate(fin_triangles):
        key = tuple(np.round(positions[tri], 9).ravel())
        keys[key] = t
    twins = 0
    for t, tri in enumerate(fin_triangles):
        reverse = tuple(np.round(positions[tri[::-1]], 9).ravel())
        other = keys.get(reverse)
        if other is None:
            continue
        twins += 1
        # The vertex normals agree with the winding of their own copy and flip between copies.
        vertex_normals = normals[fin_triangles[t]].mean(axis=0)
        assert vertex_normals @ face[t] > 0
        assert normals[fin_triangles[other]].mean(axis=0) @ vertex_normals < 0
    assert twins == len(fin_triangles)


def test_zipped_strip_covers_the_outline_once():
    # A base of 2 segments under an arched outer edge of 5: the triangles are consistently
    # wound and together cover exactly the polygon base -> outer (reversed).
    base_t, outer_t = np.linspace(0, 1, 3), np.linspace(0, 1, 6)
    base = np.stack([base_t, np.zeros(3)], -1)
    outer = np.stack([2 * outer_t - 0.5, 1 + np.sin(np.pi * outer_t)], -1)
    points = np.concatenate([base, outer])
    triangles = zipped_strip(base_t, outer_t)
    assert triangles.shape == (2 + 5, 3)
    a, b, c = (points[triangles[:, k]] for k in range(3))
    signed = 0.5 * _cross2(b - a, c - a)
    assert np.all(signed > 0)
    polygon = np.concatenate([base, outer[::-1]])
    x, y = polygon.T
    area = 0.5 * (np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))
    assert signed.sum() == pytest.approx(area, rel=1e-12)
    # A fan from a single base point.
    fan = zipped_strip(np.array([0.5]), outer_t)
    np.testing.assert_array_equal(fan[:, 0], 0)
    assert len(fan) == 5


def test_levels_spend_few_triangles_on_fins_and_keep_every_fin(model):
    counts = []
    for level, mesh in enumerate(model.levels):
        on_fin = mesh.part[mesh.triangles[:, 0]] == PART_FIN
        counts.append(int(on_fin.sum()))
        assert on_fin.sum() <= 0.3 * len(on_fin)
        for fin in model.fins:
            assert len(_rows(model, fin.name, level)) >= 2 * 3  # a triangle a side at least
    assert counts == sorted(counts, reverse=True)


def test_fins_sit_where_a_carp_has_them(model, rest):
    mesh = model.mesh(0)
    length = model.shape.length
    fins = rest[_fin_vertices(mesh)]
    joints = joint_positions(np.zeros((1, 9)), length)[0]
    # Caudal fin: beyond joint 7 by about a quarter of L.
    beyond = joints[-1, 0] - fins[:, 0].min()
    assert 0.25 * length <= beyond <= 0.27 * length
    # Dorsal fin above the back, fins below the belly, pectorals out to the sides.
    assert fins[:, 1].max() > model.shape.max_height / 2 + 0.05 * length
    assert fins[:, 1].min() < -model.shape.max_height / 2
    assert np.abs(fins[:, 2]).max() > model.shape.max_width / 2 + 0.05 * length


def _station(model, points):
    """Body station (fraction of L from the snout) of straight-fish points (..., 3)."""
    snout = 2.0 / 7.0 * model.shape.length
    return (snout - points[..., 0]) / model.shape.length


def test_caudal_fin_is_deeply_forked_with_pointed_lobes_as_tall_as_the_body(model, rest):
    length = model.shape.length
    base, outer = _edges(model, rest, "caudal")
    behind = _station(model, outer) - 1.0  # behind joint 7, fractions of L
    lower, upper = np.argmin(outer[:, 1]), np.argmax(outer[:, 1])
    assert (lower, upper) == (0, len(outer) - 1)  # the edge runs tip, notch, tip
    notch = behind[len(outer) // 2]
    tips = behind[[lower, upper]]
    assert 0.25 <= tips.min() and tips.max() <= 0.27
    assert notch < 0.55 * tips.min()  # deeply forked: the midline edge is well ahead
    # The notch is the foremost point of the trailing edge, the lobes' edges run back from it.
    assert np.argmin(behind) == len(outer) // 2
    assert np.all(np.diff(behind[len(outer) // 2 :]) > 0)
    assert np.all(np.diff(behind[: len(outer) // 2 + 1]) < 0)
    # Tip to tip about as tall as the body is deep at its widest.
    span = outer[upper, 1] - outer[lower, 1]
    assert span == pytest.approx(model.shape.max_height, rel=0.1)
    # Pointed lobes: the leading edge (from the base's end) and the trailing edge meet at the
    # tip at well under a right angle (seen from the side).
    for tip, corner, inward in ((upper, base[-1], upper - 1), (lower, base[0], lower + 1)):
        a = corner[:2] - outer[tip, :2]
        b = outer[inward, :2] - outer[tip, :2]
        angle = np.degrees(np.arccos(a @ b / np.linalg.norm(a) / np.linalg.norm(b)))
        assert angle < 45
    # The base is inside the peduncle: no wider than the body there.
    assert np.ptp(base[:, 1]) < model.shape.height(1.0)
    assert np.abs(outer[:, 2]).max() < 0.05 * length


def test_dorsal_fin_is_long_and_tallest_at_its_front(model, rest):
    base, outer = _edges(model, rest, "dorsal")
    stations = _station(model, base)
    assert stations[0] == pytest.approx(0.35, abs=0.02)
    assert stations[-1] == pytest.approx(0.65, abs=0.02)
    height = outer[:, 1] - model.shape.height(_station(model, outer)) / 2  # above the back
    assert np.argmax(height) == 0
    assert np.all(np.diff(height) < 0)
    assert height[0] > 2.5 * height[-1] > 0
    assert height[0] > 0.1 * model.shape.length


def test_anal_fin_is_small_and_near_the_tail_underside(model, rest):
    base, outer = _edges(model, rest, "anal")
    stations = _station(model, base)
    assert 0.68 < stations[0] < stations[-1] < 0.85
    assert np.all(outer[:, 1] < -model.shape.height(_station(model, outer)) / 2)
    depth = -outer[:, 1] - model.shape.height(_station(model, outer)) / 2
    assert np.argmax(depth) == 0 and depth[0] > 0.07 * model.shape.length
    _, dorsal_outer = _edges(model, rest, "dorsal")
    assert np.ptp(outer[:, 0]) < 0.6 * np.ptp(dorsal_outer[:, 0])


def _fan_geometry(model, rest, name):
    """Base middle (3,), mean ray (3,), outer edge (n, 3) and base (m, 3) of a paired fin."""
    base, outer = _edges(model, rest, name)
    root = base.mean(axis=0)
    return root, outer.mean(axis=0) - root, outer, base


@pytest.mark.parametrize("name, sign", [("pectoral_left", -1.0), ("pectoral_right", 1.0)])
def test_pectoral_fins_are_fans_held_out_sideways_back_and_down(model, rest, name, sign):
    root, ray, outer, base = _fan_geometry(model, rest, name)
    # Just behind and below the gill cover (the head ends at 2/7 L), low on the flank.
    assert 0.27 < _station(model, root) < 0.33
    half_height = model.shape.height(_station(model, root)) / 2
    assert -0.9 * half_height < root[1] < -0.3 * half_height
    # Straight fish: backwards is -x, the fish's left is -z. Out to its own side, backwards
    # at 30–45° seen from above, and angled down.
    assert sign * ray[2] > 0 and ray[0] < 0
    sweep = np.degrees(np.arctan2(abs(ray[2]), -ray[0]))
    assert 30 <= sweep <= 45
    droop = np.degrees(np.arctan2(-ray[1], np.hypot(ray[0], ray[2])))
    assert 10 <= droop <= 45
    _assert_rounded_fan(root, outer, base, model.shape.length, reach=(0.15, 0.22))


@pytest.mark.parametrize("name, sign", [("pelvic_left", -1.0), ("pelvic_right", 1.0)])
def test_pelvic_fins_are_smaller_fans_on_the_belly_under_the_dorsal_front(
    model, rest, name, sign
):
    root, ray, outer, base = _fan_geometry(model, rest, name)
    dorsal_base, _ = _edges(model, rest, "dorsal")
    front = _station(model, dorsal_base[0])
    assert front <= _station(model, root) < front + 0.15
    assert root[1] < -0.7 * model.shape.height(_station(model, root)) / 2
    assert sign * ray[2] > 0 and ray[0] < 0 and ray[1] < 0
    sweep = np.degrees(np.arctan2(abs(ray[2]), -ray[0]))
    assert 20 <= sweep <= 45
    _assert_rounded_fan(root, outer, base, model.shape.length, reach=(0.1, 0.16))
    pectoral = name.replace("pelvic", "pectoral")
    p_root, _, p_outer, _ = _fan_geometry(model, rest, pectoral)
    assert _fan_area(root, outer) < 0.7 * _fan_area(p_root, p_outer)


def _fan_area(root, outer):
    return 0.5 * np.linalg.norm(np.cross(outer[:-1] - root, outer[1:] - root), axis=1).sum()


def _assert_rounded_fan(root, outer, base, length, reach):
    """Rays from a short base spread to a rounded edge of 3 to 5 tips; the plate is flat."""
    assert 3 <= len(outer) <= 5
    rays = np.linalg.norm(outer - root, axis=1)
    assert reach[0] * length < rays.max() < reach[1] * length
    assert rays.min() > 0.4 * rays.max()
    assert np.ptp(base, axis=0).max() < 0.3 * rays.max()  # a short base
    # The rays spread: 40° to 80° between the first and last.
    first, last = (outer[k] - root for k in (0, -1))
    spread = np.degrees(np.arccos(first @ last / np.linalg.norm(first) / np.linalg.norm(last)))
    assert 40 < spread < 80
    # Flat, and convex in its plane (the edge bulges outwards: rounded, not notched).
    points = np.concatenate([base, outer[::-1]])
    centred = points - points.mean(axis=0)
    _, singular, axes = np.linalg.svd(centred)
    assert singular[2] < 1e-6 * singular[0]
    flat = centred @ axes[:2].T
    edges = np.roll(flat, -1, axis=0) - flat
    turns = _cross2(edges, np.roll(edges, -1, axis=0))
    turns = turns[np.abs(turns) > 1e-12 * length**2]  # collinear base points
    assert np.all(turns > 0) or np.all(turns < 0)


@pytest.mark.parametrize("level", [0, 1, 2, 3])
def test_paired_fins_are_mirror_images(model, rng, level):
    # Any position and heading, straight body: mirrored in the fish's median plane.
    pose = np.zeros((1, 9))
    pose[0, :3] = rng.uniform(-0.1, 0.1, 3)
    pose[0, 3:5] = rng.uniform(-1, 1, 2)
    positions, normals = model.mesh(level).evaluate(model.control_nets(pose)[0])
    rotation = body_rotation(pose[:, 3], pose[:, 4])[0]
    local = (positions - pose[0, :3]) @ rotation  # the fish frame
    local_normals = normals @ rotation
    for left, right in PAIRS:
        a, b = _rows(model, left, level), _rows(model, right, level)
        assert len(a) == len(b)
        mirror = np.array([1.0, 1.0, -1.0])
        np.testing.assert_allclose(local[b], local[a] * mirror, atol=1e-12)
        # Normals mirror too, up to the side (mirroring turns a plate's face over).
        dots = np.einsum("vi,vi->v", local_normals[b], local_normals[a] * mirror)
        np.testing.assert_allclose(np.abs(dots), 1.0, atol=1e-9)


def _link_frames(poses, link):
    """World axes (K, 3, 3) of ``link``: rows tail, up, left."""
    tail, left = link_directions(link_angles(poses)[:, link])
    rotation = body_rotation(poses[:, 3], poses[:, 4])
    frame = np.stack([tail, np.broadcast_to([0.0, 1.0, 0.0], tail.shape), left], axis=1)
    return np.einsum("kij,kaj->kai", rotation, frame)


def _random_poses(rng, count=8):
    poses = np.zeros((count, 9))
    poses[:, :3] = rng.uniform(-0.1, 0.1, (count, 3))
    poses[:, 3] = rng.uniform(-3, 3, count)
    poses[:, 4] = rng.uniform(-0.4, 0.4, count)
    poses[:, 5:] = np.radians(rng.uniform(-30, 30, (count, 4)))
    return poses


@pytest.mark.parametrize(
    "names, link, joint",
    [
        (("caudal",), 4, 5),  # the tail link, from joint 5 (index 4) to joint 7 (index 5)
        (("pectoral_left", "pectoral_right"), 0, 1),  # the rigid head, about G
        (("pelvic_left", "pelvic_right"), 2, 3),  # the link from joint 3 to joint 4
    ],
)
def test_anchored_fins_move_rigidly_with_their_link(model, rng, names, link, joint):
    mesh = model.mesh(0)
    length = model.shape.length
    rows = np.concatenate([_rows(model, name) for name in names])
    poses = _random_poses(rng)
    positions, normals = mesh.evaluate(model.control_nets(poses))
    joints = joint_positions(poses, length)
    frame = _link_frames(poses, link)
    local = np.einsum("kvd,kad->kva", positions[:, rows] - joints[:, None, joint], frame)
    np.testing.assert_allclose(local, local[:1] * np.ones((len(poses), 1, 1)), atol=1e-12)
    turned = np.einsum("kvd,kad->kva", normals[:, rows], frame)
    np.testing.assert_allclose(turned, turned[:1] * np.ones((len(poses), 1, 1)), atol=1e-9)


def test_caudal_lobes_splay_to_opposite_sides_of_the_tail(model, rest):
    _, outer = _edges(model, rest, "caudal")
    # Mostly a vertical plate in the tail's plane; the lobe tips splay to opposite sides.
    assert outer[0, 2] * outer[-1, 2] < 0


def test_median_fins_ride_on_the_bending_body(model, rng):
    """Dorsal and anal vertices keep their height, and follow the bent midline: each stays
    within a small distance of the skeleton polyline point at its own station."""
    mesh = model.mesh(0)
    length = model.shape.length
    rows = np.concatenate([_rows(model, "dorsal"), _rows(model, "anal")])
    straight = mesh.evaluate(model.control_nets(np.zeros((1, 9)))[0])[0][rows]
    stations = _station(model, straight)
    poses = np.zeros((6, 9))
    poses[:, 5:] = np.radians(rng.uniform(-20, 20, (6, 4)))
    positions = mesh.evaluate(model.control_nets(poses))[0][:, rows]
    np.testing.assert_allclose(positions[..., 1], straight[None, :, 1] * np.ones((6, 1)))
    joints = joint_positions(poses, length)  # (K, 6, 3), stations 0, 2, 3, 4, 5, 7 sevenths
    knots = np.array([0, 2, 3, 4, 5, 7]) / 7.0
    for k in range(len(poses)):
        midline = np.stack([np.interp(stations, knots, joints[k, :, d]) for d in (0, 2)], -1)
        # Beyond joint 7 (the caudal fin's region) nothing of these fins reaches.
        assert stations.max() < 1.0
        gap = np.linalg.norm(positions[k][:, [0, 2]] - midline, axis=1)
        assert gap.max() < 0.015 * length

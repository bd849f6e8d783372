"""Skeleton kinematics and the geometry of the body surface: rigid head, bending, closure,
seam, outward normals, consistent winding and volume, scaling about G."""

from __future__ import annotations

import numpy as np
import pytest

from aquarium.body import FishModel, FishShape, joint_positions
from aquarium.body.mesh import PART_BODY, PART_FIN
from aquarium.body.skeleton import G_STATION
from aquarium.pose import body_rotation


@pytest.fixture(scope="module")
def model() -> FishModel:
    return FishModel()


def _random_poses(rng: np.random.Generator, count: int, bend_deg: float = 25) -> np.ndarray:
    poses = np.zeros((count, 9))
    poses[:, :3] = rng.uniform(-0.2, 0.2, (count, 3))
    poses[:, 3] = rng.uniform(-np.pi, np.pi, count)
    poses[:, 4] = rng.uniform(-0.5, 0.5, count)
    poses[:, 5:] = np.radians(rng.uniform(-bend_deg, bend_deg, (count, 4)))
    return poses


def test_joints_of_a_straight_fish_lie_on_the_axis():
    length = 0.35
    joints = joint_positions(np.zeros((1, 9)), length)[0]
    expected_x = np.array([2, 0, -1, -2, -3, -5]) / 7 * length
    np.testing.assert_allclose(joints[:, 0], expected_x, atol=1e-15)
    np.testing.assert_allclose(joints[:, 1:], 0.0, atol=1e-15)


def test_joints_follow_heading_bends_and_keep_link_lengths(rng):
    length = 0.2
    poses = _random_poses(rng, 50)
    joints = joint_positions(poses, length)
    links = np.linalg.norm(np.diff(joints, axis=1), axis=-1)
    np.testing.assert_allclose(links, np.array([2, 1, 1, 1, 2]) / 7 * length * np.ones((50, 1)))
    np.testing.assert_allclose(joints[:, 1], poses[:, :3], atol=1e-15)  # G is joint 2
    # Heading 90°: the fish turned to its left, so the snout points to -z.
    turned = joint_positions(np.array([[0, 0, 0, np.pi / 2, 0, 0, 0, 0, 0]]), length)[0]
    np.testing.assert_allclose(turned[0], [0, 0, -2 / 7 * length], atol=1e-15)
    # Pitch up: the snout rises.
    pitched = joint_positions(np.array([[0, 0, 0, 0, 0.3, 0, 0, 0, 0]]), length)[0]
    assert pitched[0, 1] > 0 and pitched[-1, 1] < 0
    # Independent check of one bend: the angle between consecutive links is the bend angle.
    directions = np.diff(joints, axis=1)
    cosines = np.einsum("kij,kij->ki", directions[:, 1:], directions[:, :-1])
    cosines /= np.linalg.norm(directions[:, 1:], axis=-1) * np.linalg.norm(
        directions[:, :-1], axis=-1
    )
    np.testing.assert_allclose(np.arccos(np.clip(cosines, -1, 1)), np.abs(poses[:, 5:]), atol=1e-7)


def test_positive_bends_move_the_tail_to_the_left(model):
    pose = np.zeros((1, 9))
    pose[0, 5:] = np.radians(10)
    joints = joint_positions(pose, model.shape.length)[0]
    assert np.all(joints[2:, 2] < 0)  # joints 3..7 at -z
    positions, _ = model.mesh(0).evaluate(model.control_nets(pose)[0])
    body = model.mesh(0).part == PART_BODY
    # One vertex per ring point: leave out the seam's duplicate column (v = 1).
    tail = body & (model.mesh(0).uv[:, 0] > 0.8) & (model.mesh(0).uv[:, 1] < 1)
    assert positions[tail, 2].mean() < -0.02
    # Negative bends mirror the fish.
    mirrored, _ = model.mesh(0).evaluate(model.control_nets(-pose)[0])
    np.testing.assert_allclose(mirrored[tail, 2].mean(), -positions[tail, 2].mean(), rtol=1e-9)


def test_head_vertices_move_rigidly_whatever_the_bends(model, rng):
    mesh = model.mesh(0)
    head = (mesh.part == PART_BODY) & (mesh.uv[:, 0] < G_STATION)
    assert head.sum() > 50
    reference, _ = mesh.evaluate(model.control_nets(np.zeros((1, 9)))[0])
    poses = _random_poses(rng, 20, bend_deg=40)
    positions, _ = mesh.evaluate(model.control_nets(poses))
    rotation = body_rotation(poses[:, 3], poses[:, 4])
    expected = np.einsum("kij,vj->kvi", rotation, reference[head]) + poses[:, None, :3]
    np.testing.assert_allclose(positions[:, head], expected, atol=1e-13)


def test_tail_end_of_the_body_is_at_joint_seven(model, rng):
    mesh = model.mesh(0)
    tail_pole = np.flatnonzero((mesh.part == PART_BODY) & (mesh.uv[:, 0] == 1.0))
    snout_pole = np.flatnonzero((mesh.part == PART_BODY) & (mesh.uv[:, 0] == 0.0))
    assert len(tail_pole) == 1 and len(snout_pole) == 1
    poses = _random_poses(rng, 10)
    lengths = rng.uniform(0.05, 0.4, 10)
    positions, _ = mesh.evaluate(model.control_nets(poses, lengths))
    joints = joint_positions(poses, lengths)
    gap = np.linalg.norm(positions[:, tail_pole[0]] - joints[:, -1], axis=-1)
    assert np.all(gap <= 0.03 * lengths)
    np.testing.assert_allclose(positions[:, snout_pole[0]], joints[:, 0], atol=1e-12)


def test_surface_closes_at_the_poles_and_the_seam(model, rng):
    net = model.control_nets(_random_poses(rng, 1))[0]
    v = np.linspace(0, 1, 17)
    for u_end in (0.0, 1.0):
        index, r, _, _ = model.net.surface_basis(np.full(17, u_end), v)
        points = np.einsum("nk,nkd->nd", r, net[index])
        np.testing.assert_allclose(points, points[0] * np.ones((17, 1)), atol=1e-14)
    u = rng.uniform(0, 1, 30)
    seam = []
    for v_end in (0.0, 1.0):
        index, r, r_u, r_v = model.net.surface_basis(u, np.full(30, v_end))
        p, su, sv = (np.einsum("nk,nkd->nd", w, net[index]) for w in (r, r_u, r_v))
        seam.append((p, np.cross(su, sv)))
    np.testing.assert_allclose(seam[0][0], seam[1][0], atol=1e-14)
    np.testing.assert_allclose(seam[0][1], seam[1][1], atol=1e-12)


def test_mesh_seam_vertices_share_position_and_normal(model, rng):
    mesh = model.mesh(1)
    body = np.flatnonzero(mesh.part == PART_BODY)
    uv = mesh.uv[body]
    first, last = body[uv[:, 1] == 0.0], body[uv[:, 1] == 1.0]
    first = first[mesh.uv[first, 0] > 0]  # poles carry v = 0.5
    assert len(first) == len(last) == mesh.along - 1
    positions, normals = mesh.evaluate(model.control_nets(_random_poses(rng, 1))[0])
    np.testing.assert_allclose(positions[first], positions[last], atol=1e-7)
    np.testing.assert_allclose(normals[first], normals[last], atol=1e-6)


def test_pole_normals_are_finite_and_continuous(model, rng):
    net = model.control_nets(_random_poses(rng, 1))[0]
    mesh = model.mesh(0)
    positions, normals = mesh.evaluate(net)
    assert np.all(np.isfinite(normals))
    for u_end, near in ((0.0, 1e-5), (1.0, 1 - 1e-5)):
        pole = np.flatnonzero((mesh.part == PART_BODY) & (mesh.uv[:, 0] == u_end))[0]
        index, _, r_u, r_v = model.net.surface_basis(np.full(8, near), np.arange(8) / 8)
        su, sv = (np.einsum("nk,nkd->nd", w, net[index]) for w in (r_u, r_v))
        close = np.cross(su, sv)
        close /= np.linalg.norm(close, axis=-1, keepdims=True)
        assert np.all(close @ normals[pole] > 0.999)


@pytest.mark.parametrize("bend_deg", [0.0, 20.0])
def test_normals_point_outwards(model, rng, bend_deg):
    pose = np.zeros((1, 9))
    pose[0, 5:] = np.radians(bend_deg) * np.array([1, -1, 1, 1])
    pose[0, 3] = 0.7
    mesh = model.mesh(0)
    positions, normals = mesh.evaluate(model.control_nets(pose)[0])
    body = np.flatnonzero(mesh.part == PART_BODY)
    rows = np.round(mesh.uv[body, 0], 6)
    for u in np.unique(rows):
        ring = body[rows == u]
        if len(ring) == 1:  # a pole: outwards means away from the next ring's centre
            continue
        centre = positions[ring].mean(axis=0)
        outward = np.einsum("vd,vd->v", normals[ring], positions[ring] - centre)
        assert np.all(outward > 0), u
    snout, tail = body[mesh.uv[body, 0] == 0.0][0], body[mesh.uv[body, 0] == 1.0][0]
    assert normals[snout] @ (positions[snout] - positions[body].mean(axis=0)) > 0
    assert normals[tail] @ (positions[tail] - positions[body].mean(axis=0)) > 0


def _welded_body_triangles(mesh, positions):
    body = mesh.triangles[mesh.part[mesh.triangles[:, 0]] == PART_BODY].astype(np.int64)
    keys = np.round(positions / 1e-9).astype(np.int64)
    _, weld = np.unique(keys, axis=0, return_inverse=True)
    return weld.ravel()[body]


@pytest.mark.parametrize("level", [0, 1, 2, 3])
def test_body_is_closed_and_consistently_wound(model, level):
    mesh = model.mesh(level)
    pose = np.zeros((1, 9))
    pose[0, 5:] = np.radians([15, 10, -10, 20])
    positions, _ = mesh.evaluate(model.control_nets(pose)[0])
    triangles = _welded_body_triangles(mesh, positions)
    edges = np.concatenate([triangles[:, [0, 1]], triangles[:, [1, 2]], triangles[:, [2, 0]]])
    directed = {tuple(e) for e in edges}
    assert len(directed) == len(edges)  # no directed edge twice: consistent winding
    assert all((b, a) in directed for a, b in directed)  # every edge has its twin: closed


@pytest.mark.parametrize(("level", "tolerance"), [(0, 0.03), (1, 0.05)])
def test_body_volume_matches_the_elliptic_sections(model, level, tolerance):
    mesh = model.mesh(level)
    positions, _ = mesh.evaluate(model.control_nets(np.zeros((1, 9)))[0])
    body = mesh.triangles[mesh.part[mesh.triangles[:, 0]] == PART_BODY]
    a, b, c = (positions[body[:, i]] for i in range(3))
    volume = np.einsum("td,td->t", a, np.cross(b, c)).sum() / 6
    expected = model.shape.volume()  # π/4 ∫ width·height ds, from the profiles alone
    assert volume > 0
    assert abs(volume - expected) / expected < tolerance


def test_volume_scales_with_the_calibrated_sizes():
    wide = FishModel(FishShape(length=0.2, max_width=0.04, max_height=0.05))
    mesh = wide.mesh(0)
    positions, _ = mesh.evaluate(wide.control_nets(np.zeros((1, 9)))[0])
    body = mesh.triangles[mesh.part[mesh.triangles[:, 0]] == PART_BODY]
    a, b, c = (positions[body[:, i]] for i in range(3))
    volume = np.einsum("td,td->t", a, np.cross(b, c)).sum() / 6
    assert abs(volume / wide.shape.volume() - 1) < 0.03
    body = mesh.part == PART_BODY
    width = positions[body, 2].max() - positions[body, 2].min()
    height = positions[body, 1].max() - positions[body, 1].min()
    assert abs(width - 0.04) < 0.001 and abs(height - 0.05) < 0.001


def test_lengths_scale_the_fish_about_g(model, rng):
    poses = _random_poses(rng, 6)
    lengths = rng.uniform(0.05, 0.5, 6)
    scaled = model.control_nets(poses, lengths)
    plain = model.control_nets(poses)
    factor = (lengths / model.shape.length)[:, None, None]
    np.testing.assert_allclose(
        scaled - poses[:, None, :3], factor * (plain - poses[:, None, :3]), atol=1e-14
    )
    assert scaled.shape == (6, model.n_control, 3) and scaled.dtype == np.float64


def test_levels_fit_the_triangle_budget(model):
    counts = [mesh.n_triangles for mesh in model.levels]
    assert len(counts) == 4 and counts == sorted(counts, reverse=True)
    assert 1500 <= counts[0] <= 2500 and counts[-1] <= 120
    for mesh in model.levels:
        assert mesh.indices.shape == mesh.weights.shape == (mesh.n_vertices, 12)
        assert mesh.indices.dtype == np.int32 and mesh.weights.dtype == np.float32
        assert mesh.weights_du.dtype == mesh.weights_dv.dtype == np.float32
        assert mesh.triangles.dtype == np.uint32 and mesh.part.dtype == np.uint8
        assert mesh.indices.max() < model.n_control and mesh.indices.min() >= 0
        np.testing.assert_allclose(mesh.weights.sum(axis=1), 1.0, atol=1e-6)
        assert set(np.unique(mesh.part)) == {PART_BODY, PART_FIN}


def test_ring_centres_ride_on_the_bent_skeleton(model, rng):
    poses = _random_poses(rng, 5, bend_deg=35)
    nets = model.control_nets(poses).reshape(5, model.net.n_rings, 8, 3)
    centres = (nets[:, :, 0] + nets[:, :, 4]) / 2
    joints = joint_positions(poses, model.shape.length)
    for k in range(5):
        a, b = joints[k, :-1], joints[k, 1:]  # the five links
        for r in np.flatnonzero(~model.net.head_rings):
            t = np.clip(
                np.einsum("ld,ld->l", centres[k, r] - a, b - a) / ((b - a) ** 2).sum(1), 0, 1
            )
            distance = np.linalg.norm(a + t[:, None] * (b - a) - centres[k, r], axis=1).min()
            assert distance < 1e-12

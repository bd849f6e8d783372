"""Fins: linear in the control net, double-sided, attached where a carp has them, the caudal fin
rigid on the tail link."""

from __future__ import annotations

import numpy as np
import pytest

from aquarium.body import FishModel, joint_positions
from aquarium.body.mesh import PART_FIN
from aquarium.body.skeleton import link_angles, link_directions
from aquarium.pose import body_rotation


@pytest.fixture(scope="module")
def model() -> FishModel:
    return FishModel()


def _fin_vertices(mesh):
    return np.flatnonzero(mesh.part == PART_FIN)


def test_fin_weights_are_affine_and_tangents_are_vectors(model):
    for mesh in model.levels:
        fins = _fin_vertices(mesh)
        np.testing.assert_allclose(mesh.weights[fins].sum(axis=1), 1.0, atol=1e-6)
        np.testing.assert_allclose(mesh.weights_du[fins].sum(axis=1), 0.0, atol=1e-3)
        np.testing.assert_allclose(mesh.weights_dv[fins].sum(axis=1), 0.0, atol=1e-3)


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


def test_fins_sit_where_a_carp_has_them(model):
    mesh = model.mesh(0)
    length = model.shape.length
    positions, _ = mesh.evaluate(model.control_nets(np.zeros((1, 9)))[0])
    fins = positions[_fin_vertices(mesh)]
    joints = joint_positions(np.zeros((1, 9)), length)[0]
    # Caudal fin: beyond joint 7, by at most about a quarter of L.
    beyond = joints[-1, 0] - fins[:, 0].min()
    assert 0.15 * length < beyond <= 0.26 * length
    # Dorsal fin above the back, fins below the belly, pectorals out to the sides.
    assert fins[:, 1].max() > model.shape.max_height / 2 + 0.05 * length
    assert fins[:, 1].min() < -model.shape.max_height / 2
    assert np.abs(fins[:, 2]).max() > model.shape.max_width / 2 + 0.02 * length


def test_caudal_fin_moves_rigidly_with_the_tail_link(model, rng):
    mesh = model.mesh(0)
    length = model.shape.length
    caudal = _fin_vertices(mesh)[: 2 * 2 * (model.fins[0].quads[0] + 1)]  # the first fin
    poses = np.zeros((8, 9))
    poses[:, :3] = rng.uniform(-0.1, 0.1, (8, 3))
    poses[:, 3] = rng.uniform(-3, 3, 8)
    poses[:, 4] = rng.uniform(-0.4, 0.4, 8)
    poses[:, 5:] = np.radians(rng.uniform(-30, 30, (8, 4)))
    positions, _ = mesh.evaluate(model.control_nets(poses))
    joints = joint_positions(poses, length)
    tail, left = link_directions(link_angles(poses)[:, -1])
    rotation = body_rotation(poses[:, 3], poses[:, 4])
    frame = np.stack([tail, np.broadcast_to([0.0, 1.0, 0.0], tail.shape), left], axis=1)
    world_frame = np.einsum("kij,kaj->kai", rotation, frame)  # (K, 3 axes, 3)
    local = np.einsum("kvd,kad->kva", positions[:, caudal] - joints[:, None, -1], world_frame)
    np.testing.assert_allclose(local, local[:1] * np.ones((8, 1, 1)), atol=1e-12)
    # Mostly a vertical plate in the tail's plane; the lobe tips splay to opposite sides.
    assert np.abs(local[0, :, 2]).max() < 0.05 * length
    upper, lower = np.argmax(local[0, :, 1]), np.argmin(local[0, :, 1])
    assert local[0, upper, 2] * local[0, lower, 2] < 0

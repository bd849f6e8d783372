"""The factored body basis (FishMesh.separable) against the mesh's 12-term weights."""

from __future__ import annotations

import numpy as np
import pytest

from aquarium.body import FishModel
from aquarium.body.net import RING

# A bent, pitched, turned fish, so that every ring has its own frame.
POSE = np.array([0.05, 0.2, -0.03, 0.6, -0.2, 0.35, -0.3, 0.4, 0.25])


@pytest.fixture(scope="module")
def model():
    return FishModel()


def meshes(model):
    return [*model.levels, model.mesh_for(6, 4), model.mesh_for(12, 12)]


def test_factors_reproduce_the_mesh_weights(model):
    for mesh in meshes(model):
        sep = mesh.separable
        vb = sep.n_vertices
        assert vb == np.count_nonzero(mesh.part == 0)
        assert np.all(mesh.part[:vb] == 0)  # the body vertices come first
        index, w, w_u, w_v = sep.expand()
        np.testing.assert_array_equal(index, mesh.indices[:vb])
        np.testing.assert_allclose(w, mesh.weights[:vb], atol=2e-7)
        # S_u and S_v agree everywhere but at the tail pole, where the pair is (S_v, -S_u).
        np.testing.assert_allclose(w_u[:-1], mesh.weights_du[:vb - 1], atol=1e-5)
        np.testing.assert_allclose(w_v[:-1], mesh.weights_dv[:vb - 1], atol=1e-5)
        np.testing.assert_allclose(w_u[-1], mesh.weights_dv[vb - 1], atol=1e-5)
        np.testing.assert_allclose(w_v[-1], -mesh.weights_du[vb - 1], atol=1e-5)
        # Partition of unity: positions weights sum to 1, tangent weights to 0.
        np.testing.assert_allclose(sep.along.sum(1) * sep.around.sum(1), 1.0, atol=1e-12)
        np.testing.assert_allclose(sep.along_du.sum(1), 0.0, atol=1e-9)


def test_factored_sums_evaluate_the_surface(model):
    net = model.control_nets(POSE[None])[0]  # (n_control, 3)
    rings = net.reshape(-1, RING, 3)
    for mesh in meshes(model):
        sep = mesh.separable
        vb = sep.n_vertices
        # The sums as the vertex shader does them: per ring the three points around, then the
        # four rings along.
        position = np.zeros((vb, 3))
        s_u = np.zeros((vb, 3))
        s_v = np.zeros((vb, 3))
        for i in range(4):
            ring = rings[sep.ring + i]  # (Vb, 8, 3)
            points = np.stack(
                [ring[np.arange(vb), (sep.point + j) % RING] for j in range(3)], axis=1
            )  # (Vb, 3, 3)
            around = np.einsum("vj,vjc->vc", sep.around, points)
            around_dv = np.einsum("vj,vjc->vc", sep.around_dv, points)
            position += sep.along[:, i, None] * around
            s_u += sep.along_du[:, i, None] * around
            s_v += sep.along_dv[:, i, None] * around_dv
        normal = np.cross(s_u, s_v)
        normal /= np.linalg.norm(normal, axis=1, keepdims=True)
        expected_position, expected_normal = mesh.evaluate(net)
        np.testing.assert_allclose(position, expected_position[:vb], atol=1e-12)
        np.testing.assert_allclose(normal, expected_normal[:vb], atol=1e-9)

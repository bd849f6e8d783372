"""The GPU's vertex data (aquarium.render.fish_geometry) summed as the shaders sum it, on the
ring frames the renderer uploads, against the body model's own evaluation."""

from __future__ import annotations

import numpy as np
import pytest

from aquarium.body import FishModel
from aquarium.body.mesh import PART_FIN
from aquarium.render.fish_geometry import FIN_TERMS, level_geometry
from aquarium.render.lod import RENDER_LEVELS

# A bent, pitched, turned fish of a non-default length, so every ring has its own frame.
POSE = np.array([0.05, 0.2, -0.03, 0.6, -0.2, 0.35, -0.3, 0.4, 0.25])
LENGTH = 0.13


@pytest.fixture(scope="module")
def model():
    return FishModel()


def test_world_frames_give_the_control_net(model):
    frames = model.net.world_frames(POSE[None], np.array([LENGTH]))[0]  # (R, 3, 3)
    net = model.control_nets(POSE[None], np.array([LENGTH]))[0].reshape(-1, 8, 3)
    np.testing.assert_allclose(model.net.frame_pattern @ frames, net, atol=1e-15)
    # The two half-axes of every ring are perpendicular (no roll, bends about the up axis).
    np.testing.assert_allclose(np.einsum("rd,rd->r", frames[:, 1], frames[:, 2]), 0, atol=1e-15)


@pytest.mark.parametrize("along, around", RENDER_LEVELS)
def test_shader_sums_evaluate_the_mesh(model, along, around):
    mesh = model.mesh_for(along, around)
    geometry = level_geometry(mesh, model.net)
    frames = model.net.world_frames(POSE[None], np.array([LENGTH]))[0].reshape(-1, 3)
    net = model.control_nets(POSE[None], np.array([LENGTH]))[0]
    positions, normals = mesh.evaluate(net)

    # Bodies, as fish_body.vert: per ring i the three frame rows, then the four rings.
    rows = geometry.body_rows
    ring = rows[:, 0].view(np.int32)
    along_w, along_du, along_dv = rows[:, 1:5], rows[:, 5:9], rows[:, 9:13]
    around_w, around_dv = rows[:, 13:16], rows[:, 16:19]
    position = np.zeros((len(rows), 3))
    s_u = np.zeros_like(position)
    s_v = np.zeros_like(position)
    for i in range(4):
        ring_rows = frames[3 * (ring + i)[:, None] + np.arange(3)]  # (Vb, 3, 3)
        point = np.einsum("vc,vcd->vd", around_w, ring_rows)
        point_dv = np.einsum("vc,vcd->vd", around_dv, ring_rows)
        position += along_w[:, i, None] * point
        s_u += along_du[:, i, None] * point
        s_v += along_dv[:, i, None] * point_dv
    normal = np.cross(s_u, s_v)
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    vb = len(rows)
    np.testing.assert_allclose(position, positions[:vb], atol=2e-7)  # float32 factors
    np.testing.assert_allclose(normal, normals[:vb], atol=2e-5)

    # Fins, as fish_fin.vert: 6 frame-row terms; each kept vertex is one of the mesh's.
    rows = geometry.fin_rows
    index = rows[:, :FIN_TERMS].view(np.int32)
    weights = [rows[:, FIN_TERMS * (1 + k) : FIN_TERMS * (2 + k)] for k in range(3)]
    fin_position, f_u, f_v = (np.einsum("vk,vkd->vd", w, frames[index]) for w in weights)
    fin_normal = np.cross(f_u, f_v)
    fin_normal /= np.linalg.norm(fin_normal, axis=1, keepdims=True)
    fins = np.flatnonzero(mesh.part == PART_FIN)
    distance = np.linalg.norm(fin_position[:, None] - positions[fins][None], axis=-1)
    nearest = distance.argmin(axis=1)
    assert distance.min(axis=1).max() < 2e-7
    # Same point, same plate: the normal is the mesh's, or its other side's.
    alignment = np.abs(np.einsum("vd,vd->v", fin_normal, normals[fins][nearest]))
    assert alignment.min() > 1 - 1e-6

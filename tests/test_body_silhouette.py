"""Silhouettes in the orthographic views: areas, extents and placement read back from masks."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from aquarium.body import FishModel
from aquarium.body.mesh import PART_BODY
from aquarium.views import OrthoView

PPM = 2000.0  # pixels per metre: a 0.2 m fish is 400 pixels long


@pytest.fixture(scope="module")
def model() -> FishModel:
    return FishModel()


def _view(name: str) -> OrthoView:
    return OrthoView(name=name, size=(640, 480), centre=(-0.02, 0.0), pixels_per_metre=PPM)


def _shoelace(polygon: np.ndarray) -> float:
    x, y = polygon.T
    return 0.5 * abs(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))


def test_top_silhouette_area_equals_the_projected_outline_polygon(model):
    view = _view("top")
    pose = np.zeros(9)
    mask = model.silhouette(pose, view, fins=False)
    # Independent outline: for a straight fish seen from above, the widest points of every row
    # of the mesh are its left (v = 0) and right (v = 1/2) vertices.
    mesh = model.mesh(1)
    positions, _ = mesh.evaluate(model.control_nets(pose[None])[0])
    body = mesh.part == PART_BODY
    u, v = mesh.uv[:, 0], mesh.uv[:, 1]
    left = np.flatnonzero(body & ((v == 0) | (u == 0) | (u == 1)))
    right = np.flatnonzero(body & (v == 0.5) & (u > 0) & (u < 1))
    left, right = left[np.argsort(u[left])], right[np.argsort(u[right])]
    polygon = view.project(positions[np.concatenate([left, right[::-1]]), ::1])
    expected = _shoelace(polygon)
    area = np.count_nonzero(mask)
    assert abs(area - expected) / expected < 0.02
    assert set(np.unique(mask)) == {0, 255} and mask.dtype == np.uint8 and mask.shape == (480, 640)


def test_top_view_length_is_body_plus_caudal_fin(model):
    view = _view("top")
    body_only = model.silhouette(np.zeros(9), view, fins=False)
    cols = np.flatnonzero(body_only.any(axis=0))
    assert abs((cols[-1] - cols[0] + 1) - model.shape.length * PPM) <= 3
    rows = np.flatnonzero(body_only.any(axis=1))
    assert abs((rows[-1] - rows[0] + 1) - model.shape.max_width * PPM) <= 3
    with_fins = model.silhouette(np.zeros(9), view)
    cols = np.flatnonzero(with_fins.any(axis=0))
    extent = (cols[-1] - cols[0] + 1) / PPM / model.shape.length
    assert 1.15 < extent < 1.27  # the caudal fin adds up to about a quarter of L


def test_front_view_height_is_the_max_height(model):
    mask = model.silhouette(np.zeros(9), _view("front"), fins=False)
    rows = np.flatnonzero(mask.any(axis=1))
    assert abs((rows[-1] - rows[0] + 1) - model.shape.max_height * PPM) <= 3
    cols = np.flatnonzero(mask.any(axis=0))
    assert abs((cols[-1] - cols[0] + 1) - model.shape.length * PPM) <= 3


def test_silhouette_follows_g_and_length(model):
    view = _view("front")
    pose = np.array([0, 0, 0, 0.3, 0.1, 0.2, 0.1, -0.2, 0.3])
    base = model.silhouette(pose, view)
    moved = pose.copy()
    moved[0] += 12 / PPM  # 12 pixels right
    moved[1] += 5 / PPM  # 5 pixels up
    shifted = model.silhouette(moved, view)
    # Identical up to the rounding of a few edge pixels (the shift is not exact in floats).
    assert np.count_nonzero(shifted[:-5, 12:] != base[5:, :-12]) <= 10
    small = model.silhouette(pose, view, length=0.1)
    ratio = np.count_nonzero(small) / np.count_nonzero(base)
    assert abs(ratio - 0.25) < 0.02


def test_bent_fish_is_bent_in_the_top_view(model):
    view = _view("top")
    pose = np.zeros(9)
    pose[5:] = np.radians(15)
    mask = model.silhouette(pose, view, fins=False)
    rows, cols = np.nonzero(mask)
    tail = cols < np.percentile(cols, 10)
    # -z is up in the top image: a tail bent to the fish's left sits above the head's row.
    assert rows[tail].mean() < rows[cols > np.percentile(cols, 90)].mean() - 20


def test_outline_encloses_the_silhouette(model):
    view = _view("top")
    pose = np.array([0, 0, 0, 0.5, 0, 0.2, 0.2, 0.1, 0.1])
    mask = model.silhouette(pose, view)
    outline = model.outline(pose, view)
    assert outline.ndim == 2 and outline.shape[1] == 2 and len(outline) > 50
    refilled = np.zeros_like(mask)
    cv2.fillPoly(refilled, [np.round(outline - 0.5).astype(np.int32)], 255)
    overlap = np.count_nonzero(refilled & mask) / np.count_nonzero(refilled | mask)
    assert overlap > 0.98
    area = _shoelace(outline)
    assert abs(area - np.count_nonzero(mask)) / area < 0.05


@pytest.mark.parametrize("along, around", [(18, 16), (10, 8), (6, 4)])
def test_chord_deviation_bounds_the_outline_error_seen_from_top_and_front(along, around):
    # The level of detail trusts chord_deviation as the outline's error in any view; measure
    # it independently: the body silhouette of the coarse mesh against a very fine one, each
    # filled by cv2 at 20 px per mm, compared with distance transforms.
    from aquarium.body.mesh import chord_deviation

    model = FishModel(levels=((along, around, 2), (96, 96, 0)))
    pose = np.radians([0.0, 0.0, 0.0, 0.0, 0.0, 15.0, 15.0, 15.0, 15.0])
    net = model.control_nets(pose[None])[0]
    bound = chord_deviation(model.mesh(0), model.net, net)
    ppm = 20000.0
    worst = 0.0
    for name in ("top", "front"):
        view = OrthoView(name=name, size=(5200, 2400), centre=(-0.045, 0.0), pixels_per_metre=ppm)
        coarse, fine = (model.silhouette(pose, view, fins=False, level=k) for k in (0, 1))
        assert coarse[:, 0].max() == 0 and coarse[:, -1].max() == 0  # the fish is all in view
        to_coarse = cv2.distanceTransform(255 - coarse, cv2.DIST_L2, 5)
        to_fine = cv2.distanceTransform(255 - fine, cv2.DIST_L2, 5)
        worst = max(worst, to_coarse[fine > 0].max(), to_fine[coarse > 0].max())
    worst /= ppm
    assert worst <= 1.05 * bound + 2.0 / ppm
    # A bound over every view and edge, not a loose one: seen from top and front the outline
    # strays about half of it (measured 0.48-0.53).
    assert worst >= 0.4 * bound


@pytest.mark.parametrize("name", ["top", "front"])
def test_batched_body_outlines_fill_like_the_mesh_silhouette(model, name):
    # The analytic outline is the exact surface's; the finest mesh is within its chord error
    # (well under a pixel here), so the two masks differ only along the boundary.
    from aquarium.body.silhouette import BodyOutline

    rng = np.random.default_rng(3)
    view = OrthoView(name, (640, 480), (0.0, 0.1 if name == "front" else 0.0), 1500.0)
    poses = np.zeros((6, 9))
    poses[:, 1] = 0.1
    # Headings away from end-on in the side view: there the outline is a disc-like blob.
    poses[:, 3] = rng.uniform(-0.9, 0.9, 6) + rng.integers(0, 2, 6) * np.pi
    poses[:, 4] = rng.uniform(-0.4, 0.4, 6)
    poses[:, 5:] = rng.uniform(-0.3, 0.3, (6, 4))
    masks = BodyOutline(model.net).masks(poses, view, (0, 0, 640, 480))
    for pose, mask in zip(poses, masks, strict=True):
        reference = model.silhouette(pose, view, fins=False, level=0) > 0
        ours = mask > 0
        perimeter = cv2.arcLength(cv2.findContours(
            reference.astype(np.uint8), cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)[0][0], True)
        # At most a band of half a pixel along the boundary differs.
        assert np.count_nonzero(reference ^ ours) < 0.5 * perimeter
        assert abs(int(ours.sum()) - int(reference.sum())) < 0.03 * reference.sum()

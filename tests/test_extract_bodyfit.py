"""Body calibration: the height profile read off a side silhouette at a known pose, the
snout's shape in the profile, and shape files from before the snout powers existed."""

from __future__ import annotations

import json

import numpy as np
import pytest

from aquarium.body.net import BodyNet
from aquarium.body.shape import FishShape, profile
from aquarium.body.shape_file import read_shape, shape_document
from aquarium.body.silhouette import BodyOutline
from aquarium.errors import AquariumError
from aquarium.extract import bodyfit
from aquarium.views import OrthoView

SIDE = OrthoView("front", (400, 200), (0.0, 0.1), 2000.0)  # a 0.1 m fish is 200 px long
TRUE = FishShape(length=0.1, max_width=0.012, max_height=0.024, tallest_at=0.45,
                 peduncle_height=0.3, snout_height=0.8)


def test_the_snout_power_shapes_only_the_front_of_the_profile():
    s = np.linspace(0.0, 1.0, 201)
    round_, pointed = profile(s, 0.4, 0.3), profile(s, 0.4, 0.3, power=0.8)
    # (1 - t^2)^p at t = (peak - s) / peak: the quarter ellipse at p = 1/2.
    front = s <= 0.4
    np.testing.assert_allclose(round_[front], np.sqrt(1 - ((0.4 - s[front]) / 0.4) ** 2))
    assert np.all(pointed[front][1:-1] < round_[front][1:-1])
    np.testing.assert_array_equal(round_[~front], pointed[~front])
    with pytest.raises(ValueError):
        FishShape(snout_width=3.0)


@pytest.mark.parametrize("heading_deg", [0.0, 30.0, 180.0])
def test_the_height_profile_is_read_off_a_side_silhouette(heading_deg):
    pose = np.array([0.0, 0.1, 0.0, np.radians(heading_deg), np.radians(5.0), 0, 0, 0, 0])
    outline = BodyOutline(BodyNet(TRUE))
    box = (0, 0, *SIDE.size)
    mask = outline.masks(pose[None], SIDE, box, np.array([TRUE.length]))[0]
    stations, heights = bodyfit.heights_along(mask, box, SIDE, pose, TRUE.length)
    start = FishShape(length=0.1, max_width=0.012)  # the carp's round profile
    fitted = bodyfit.calibrate_height(start, stations, heights, SIDE.pixels_per_metre)
    # Heights are whole pixel runs (48 px at the tallest): the maximum within 1.5 px; the
    # profile within 5 % of the tallest height everywhere.
    assert abs(fitted.max_height - TRUE.max_height) * SIDE.pixels_per_metre < 1.5
    s = np.linspace(0.0, 1.0, 101)
    assert np.max(np.abs(fitted.height(s) - TRUE.height(s))) < 0.05 * TRUE.max_height
    assert fitted.max_width == start.max_width and fitted.length == start.length


def test_a_fish_facing_the_side_camera_leaves_the_height_profile_alone():
    pose = np.array([0.0, 0.1, 0.0, np.radians(80.0), 0, 0, 0, 0, 0])
    outline = BodyOutline(BodyNet(TRUE))
    box = (0, 0, *SIDE.size)
    mask = outline.masks(pose[None], SIDE, box, np.array([TRUE.length]))[0]
    stations, heights = bodyfit.heights_along(mask, box, SIDE, pose, TRUE.length)
    assert bodyfit.calibrate_height(TRUE, stations, heights, SIDE.pixels_per_metre) is None


def test_a_shape_file_without_snout_powers_reads_as_round(tmp_path):
    doc = shape_document(FishShape(length=0.05))
    del doc["snout_width"], doc["snout_height"]
    path = tmp_path / "old.shape.json"
    path.write_text(json.dumps(doc))
    assert read_shape(path) == FishShape(length=0.05)
    doc["snout_height"] = "pointed"
    path.write_text(json.dumps(doc))
    with pytest.raises(AquariumError, match="snout_height must be a number"):
        read_shape(path)

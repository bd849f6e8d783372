"""calib.json: round trip, the rectangle -> OrthoView mapping, mirrored views, every defect."""

from __future__ import annotations

import json

import numpy as np
import pytest

from aquarium.errors import AquariumError
from aquarium.extract.calibration import (
    Calibration,
    read_calibration,
    view_from_rectangle,
    write_calibration,
)
from aquarium.tank import Tank
from aquarium.views import OrthoView

ISSUE_EXAMPLE = """{"format": "aquarium-calibration", "version": 1,
 "tank": [0.9, 0.45, 0.45],
 "top":  {"size": [640, 480], "centre": [0.0, 0.0],   "pixels_per_metre": 700.0},
 "side": {"size": [640, 480], "centre": [0.0, 0.225], "pixels_per_metre": 700.0}}
"""


def test_the_issue_example_reads_as_top_and_front_views(tmp_path):
    path = tmp_path / "calib.json"
    path.write_text(ISSUE_EXAMPLE)
    calib = read_calibration(path)
    assert calib.tank == Tank(0.9, 0.45, 0.45)
    assert calib.top == OrthoView("top", (640, 480), (0.0, 0.0), 700.0)
    assert calib.side == OrthoView("front", (640, 480), (0.0, 0.225), 700.0)
    # The tank's corner (x, y, z) = (0.45, 0, 0.225): right of centre in both, at the floor.
    corner = np.array([0.45, 0.0, 0.225])
    np.testing.assert_allclose(calib.top.project(corner), [320 + 315, 240 + 157.5])
    np.testing.assert_allclose(calib.side.project(corner), [320 + 315, 240 + 157.5])


def test_write_then_read_gives_the_same_calibration(tmp_path):
    calib = Calibration(
        Tank(0.6, 0.3, 0.25),
        OrthoView("top", (512, 384), (0.01, -0.02), 812.5),
        OrthoView("front", (320, 240), (0.0, 0.15), 450.0, mirror=True),
    )
    path = tmp_path / "calib.json"
    write_calibration(path, calib)
    assert read_calibration(path) == calib
    doc = json.loads(path.read_text())
    assert doc["side"]["mirror"] is True and "mirror" not in doc["top"]
    assert doc["format"] == "aquarium-calibration" and doc["version"] == 1


def test_a_top_view_alone_is_a_calibration(tmp_path):
    path = tmp_path / "calib.json"
    doc = json.loads(ISSUE_EXAMPLE)
    del doc["side"]
    path.write_text(json.dumps(doc))
    assert read_calibration(path).side is None


def test_mirror_flips_columns_about_the_centre_only():
    plain = OrthoView("front", (400, 300), (0.05, 0.2), 1000.0)
    mirrored = OrthoView("front", (400, 300), (0.05, 0.2), 1000.0, mirror=True)
    points = np.array([[0.05, 0.2, 0.0], [0.15, 0.1, 0.3], [-0.1, 0.25, -0.1]])
    a, b = plain.project(points), mirrored.project(points)
    np.testing.assert_allclose(b[:, 0], 400 - a[:, 0])  # columns grow with -x
    np.testing.assert_allclose(b[:, 1], a[:, 1])
    assert b[1, 0] == pytest.approx(200 - 100)  # 0.1 m right of centre -> 100 px left


@pytest.mark.parametrize("mirror", [False, True])
@pytest.mark.parametrize("which", ["top", "side"])
def test_rectangle_corners_project_onto_the_tank_corners(which, mirror):
    tank = Tank(0.9, 0.45, 0.45)
    rect = (40.0, 60.0, 600.0, 340.0)  # 560 px for 0.9 m, 280 px for 0.45 m: 622 px/m each
    view = view_from_rectangle(which, (640, 480), rect, tank, mirror=mirror)
    assert view.pixels_per_metre == pytest.approx(560 / 0.9)
    if which == "top":  # x × z: (-x, -z) is the top-left corner (rows grow with z)
        near, far = [-0.45, 0.2, -0.225], [0.45, 0.2, 0.225]
    else:  # x × y: the water surface is the top edge (rows grow with -y)
        near, far = [-0.45, 0.45, 0.0], [0.45, 0.0, 0.0]
    got = view.project(np.array([near, far]))
    x0, y0, x1, y1 = rect
    expected = [[x1, y0], [x0, y1]] if mirror else [[x0, y0], [x1, y1]]
    np.testing.assert_allclose(got, expected, atol=1e-9)


def test_rectangle_with_unequal_scales_is_refused_with_the_view_and_how_much():
    tank = Tank(0.9, 0.45, 0.45)
    view_from_rectangle("side", (640, 480), (0, 0, 630, 330), tank)  # 700 vs 733 px/m: 4.6 %
    with pytest.raises(AquariumError, match=r"--side-rect: .* 6\.\d% apart"):
        view_from_rectangle("side", (640, 480), (0, 0, 630, 335), tank)  # 700 vs 744: 6.1 %


DEFECTS = [
    ("format", lambda d: d.update(format="other"), "format must be"),
    ("version", lambda d: d.update(version=2), "version 2 is not supported"),
    ("tank", lambda d: d.update(tank=[0.9, 0.45]), "tank: expected a list of 3 numbers"),
    ("tank<0", lambda d: d.update(tank=[0.9, -0.45, 0.45]), "tank: every value must be positive"),
    ("no top", lambda d: d.pop("top"), "missing key 'top'"),
    ("size", lambda d: d["top"].update(size=[640.5, 480]), "top.size: expected whole pixel"),
    ("centre", lambda d: d["side"].update(centre="middle"), "side.centre: expected a list"),
    ("ppm", lambda d: d["side"].update(pixels_per_metre=0), "side.pixels_per_metre: every"),
    ("key", lambda d: d["top"].update(miror=True), "top: unknown key"),
    ("mirror", lambda d: d["top"].update(mirror="yes"), "top.mirror: expected true or false"),
    ("missing", lambda d: d["side"].pop("size"), "side: missing key 'size'"),
]


@pytest.mark.parametrize("name,edit,message", DEFECTS, ids=[d[0] for d in DEFECTS])
def test_every_defect_is_one_line_naming_the_file(tmp_path, name, edit, message):
    doc = json.loads(ISSUE_EXAMPLE)
    edit(doc)
    path = tmp_path / "calib.json"
    path.write_text(json.dumps(doc))
    with pytest.raises(AquariumError) as err:
        read_calibration(path)
    text = str(err.value)
    assert text.startswith(str(path)) and message in text and "\n" not in text


def test_not_json_and_missing_file_are_one_line(tmp_path):
    path = tmp_path / "calib.json"
    path.write_text("{not json")
    with pytest.raises(AquariumError, match="not JSON"):
        read_calibration(path)
    with pytest.raises(AquariumError, match="no such file"):
        read_calibration(tmp_path / "absent.json")

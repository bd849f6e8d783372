"""library.json: round trips, speed bins, and one clear line for every kind of bad file."""

from __future__ import annotations

import json

import numpy as np
import pytest

from aquarium.errors import AquariumError
from aquarium.motion.library import (
    FORMAT,
    LABELS,
    VERSION,
    Segment,
    SegmentLibrary,
    library_document,
    read_library,
    write_library,
)


def _relative_poses(rng: np.random.Generator, n: int) -> np.ndarray:
    """(n, 9) radians whose first row is at the origin with heading 0, like a real segment."""
    poses = rng.uniform(-0.5, 0.5, size=(n, 9))
    poses[0, :4] = 0.0
    return poses


def _library(rng: np.random.Generator) -> SegmentLibrary:
    segments = [
        Segment(
            id=i,
            label=LABELS[i % 4],
            source_file="capture/poses.csv",
            first_frame=10 * i,
            last_frame=10 * i + n - 1,
            v_begin=float(rng.uniform(0, 0.2)),
            v_end=float(rng.uniform(0, 0.2)),
            poses=_relative_poses(rng, n),
            fish="2" if i == 3 else None,
        )
        for i, n in enumerate([5, 9, 2, 17, 4])
    ]
    return SegmentLibrary(
        fps=30.0, body_length_m=0.2, speed_bins=np.array([0.0, 0.05, 0.1, 0.2]), segments=segments
    )


def test_round_trip_keeps_everything_within_file_rounding(tmp_path, rng):
    library = _library(rng)
    path = tmp_path / "library.json"
    write_library(path, library)
    back = read_library(path)
    assert back.fps == library.fps and back.body_length_m == library.body_length_m
    np.testing.assert_array_equal(back.speed_bins, library.speed_bins)
    assert len(back.segments) == len(library.segments)
    for a, b in zip(library.segments, back.segments, strict=True):
        assert (a.id, a.label, a.source_file, a.first_frame, a.last_frame, a.fish) == (
            b.id,
            b.label,
            b.source_file,
            b.first_frame,
            b.last_frame,
            b.fish,
        )
        assert b.v_begin == pytest.approx(a.v_begin, abs=1e-6)
        assert b.v_end == pytest.approx(a.v_end, abs=1e-6)
        assert b.poses.shape == a.poses.shape
        np.testing.assert_allclose(b.poses[:, :3], a.poses[:, :3], atol=0.6e-6)
        np.testing.assert_allclose(
            np.degrees(b.poses[:, 3:]), np.degrees(a.poses[:, 3:]), atol=0.6e-4
        )


def test_file_holds_degrees_in_csv_column_order(tmp_path, rng):
    library = _library(rng)
    path = tmp_path / "library.json"
    write_library(path, library)
    doc = json.loads(path.read_text())
    assert doc["format"] == FORMAT and doc["version"] == VERSION
    first = doc["segments"][1]
    assert first["source"] == {"file": "capture/poses.csv", "first_frame": 10, "last_frame": 18}
    assert "fish" in doc["segments"][3]["source"]
    row = first["poses"][4]
    expected = library.segments[1].poses[4]
    assert row[:3] == pytest.approx(expected[:3], abs=1e-6)
    assert row[3:] == pytest.approx(np.degrees(expected[3:]), abs=1e-4)
    # each pose row is one line of the file
    assert sum(len(s.poses) for s in library.segments) <= len(path.read_text().splitlines())


def test_speed_bin_of_scalars_and_arrays():
    library = SegmentLibrary(
        fps=30.0, body_length_m=0.2, speed_bins=np.array([0.0, 0.1, 0.2, 0.3]), segments=[]
    )
    assert library.speed_bin(0.05) == 0 and isinstance(library.speed_bin(0.05), int)
    # an inner edge belongs to the bin above; out-of-range speeds are clipped into 0..B-1
    speeds = np.array([[0.0, 0.1, 0.15], [0.2, 0.3, 0.9]])
    np.testing.assert_array_equal(library.speed_bin(speeds), [[0, 1, 1], [2, 2, 2]])
    assert library.speed_bin(-1.0) == 0


def test_write_refuses_nan_poses_and_leaves_no_file(tmp_path, rng):
    library = _library(rng)
    library.segments[2].poses[1, 5] = np.nan
    path = tmp_path / "library.json"
    with pytest.raises(ValueError, match="NaN"):
        write_library(path, library)
    assert not path.exists() and list(tmp_path.iterdir()) == []


def test_write_to_missing_folder_is_one_line(tmp_path, rng):
    with pytest.raises(AquariumError, match="does not exist"):
        write_library(tmp_path / "nope" / "library.json", _library(rng))


def _good_document(rng) -> dict:
    return json.loads(json.dumps(library_document(_library(rng))))


def _set(doc: dict, path: tuple, value) -> None:
    target = doc
    for key in path[:-1]:
        target = target[key]
    if value is _DELETE:
        del target[path[-1]]
    else:
        target[path[-1]] = value


_DELETE = object()

BAD_CASES = [
    (("format",), "aquarium-poses", "not a segment library"),
    (("format",), _DELETE, "missing key 'format'"),
    (("version",), 2, "unsupported version 2"),
    (("version",), "1", "unsupported version '1'"),
    (("fps",), _DELETE, "missing key 'fps'"),
    (("fps",), 0, "fps: must be positive"),
    (("body_length_m",), "0.2", "body_length_m: expected a number"),
    (("speed_bins",), [0.0, 0.2, 0.1], "strictly increasing"),
    (("speed_bins",), [0.0], "at least 2 bin edges"),
    (("segments",), [], "holds no segment"),
    (("segments",), {}, "segments: expected a list"),
    (("segments", 1, "label"), "backflip", "segments[1].label: 'backflip' is not one of"),
    (("segments", 0, "source"), _DELETE, "segments[0]: missing key 'source'"),
    (("segments", 0, "source", "last_frame"), _DELETE, "missing key 'last_frame'"),
    (("segments", 0, "source", "first_frame"), 1.5, "first_frame: expected a whole number"),
    (("segments", 0, "v_end"), -0.1, "v_end: speed must not be negative"),
    (("segments", 0, "v_begin"), None, "v_begin: expected a number, got null"),
    (("segments", 1, "poses", 3), [0.0] * 8, "segments[1].poses[3]: expected 9 values"),
    (("segments", 1, "poses", 3, 4), "x", "poses[3][4]: expected a number"),
    (("segments", 1, "poses", 0, 0), 0.01, "first pose is not at the origin"),
    (("segments", 1, "poses", 0, 3), 2.0, "first pose is not at the origin"),
    (("segments", 1, "poses"), [[0.0] * 9], "at least 2 pose rows"),
    (("segments", 1, "source", "last_frame"), 30, "9 rows, but frames 10..30 are 21"),
    (("segments", 2, "id"), 0, "id 0 is also used by segments[0]"),
]


@pytest.mark.parametrize(("where", "value", "message"), BAD_CASES)
def test_bad_library_fails_with_one_line(tmp_path, rng, where, value, message):
    doc = _good_document(rng)
    _set(doc, where, value)
    path = tmp_path / "bad.json"
    path.write_text(json.dumps(doc))
    with pytest.raises(AquariumError) as info:
        read_library(path)
    text = str(info.value)
    assert message in text and str(path) in text and "\n" not in text


def test_nan_in_file_is_rejected(tmp_path, rng):
    doc = _good_document(rng)
    doc["segments"][2]["poses"][1][6] = float("nan")
    path = tmp_path / "nan.json"
    path.write_text(json.dumps(doc))  # Python's json writes the non-standard token NaN
    with pytest.raises(AquariumError, match=r"segments\[2\]\.poses\[1\]\[6\]: is nan"):
        read_library(path)


@pytest.mark.parametrize(
    ("text", "message"),
    [("", "not JSON"), ('{"format": ', "not JSON"), ("[1, 2]", "expected an object")],
)
def test_not_a_library_document(tmp_path, text, message):
    path = tmp_path / "bad.json"
    path.write_text(text)
    with pytest.raises(AquariumError, match=message):
        read_library(path)


def test_missing_file_is_named(tmp_path):
    with pytest.raises(AquariumError, match="no such file"):
        read_library(tmp_path / "nope.json")

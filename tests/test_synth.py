"""`aquarium synth`: output reads back; every bad input is one line, exit 2, no file."""

from __future__ import annotations

import json
from importlib import resources

import numpy as np
import pytest
from motion_fixtures import constructed_library, segment_poses

from aquarium.cli import main
from aquarium.motion.graph import PITCH_JUMP_MAX_RAD
from aquarium.motion.library import Segment, SegmentLibrary, write_library
from aquarium.motion.synthetic_library import DEFAULT_LIBRARY_ASSET, read_default_library
from aquarium.pose import RZ, read_poses
from aquarium.tank import Tank


@pytest.fixture
def library(tmp_path):
    path = tmp_path / "library.json"
    write_library(path, constructed_library())
    return path


def test_output_reads_back(tmp_path, library, capsys):
    out = tmp_path / "out.csv"
    rc = main(["synth", "--library", str(library), "--frames", "50", "--seed", "3", "--out",
               str(out), "--fish", "3", "--control-points", "0.2,0.2,0;-0.2,0.2,0"])
    assert rc == 0
    track = read_poses(out)
    assert len(track.poses) == 150
    np.testing.assert_array_equal(track.frame, np.repeat(np.arange(50), 3))
    np.testing.assert_array_equal(track.extra["fish"].astype(int), np.tile(np.arange(3), 50))
    assert set(track.extra["label"]) <= {"deceleration", "acceleration", "left_turn",
                                         "right_turn"}
    assert set(track.extra["target"].astype(int)) <= {-1, 0, 1}
    assert track.extra["segment_id"].astype(int).min() >= 0
    assert "50 frames, 3 fish" in capsys.readouterr().err


def _bad_library(tmp_path):
    path = tmp_path / "nocycle.json"
    segs = [Segment(0, "acceleration", "t", 0, 9, 0.05, 0.14, segment_poses(10, 0.05, 0.14))]
    write_library(path, SegmentLibrary(30.0, 0.1, np.array([0.0, 0.1, 0.18, 0.3]), segs))
    return path


def _straight_library(tmp_path):
    # Segments that can follow each other for ever, but none turns: no orbit keeps a fish in.
    path = tmp_path / "straight.json"
    segs = [Segment(i, "acceleration", "t", 0, 29, 0.05, 0.05, segment_poses(30, 0.05, 0.05))
            for i in range(2)]
    write_library(path, SegmentLibrary(30.0, 0.1, np.array([0.0, 0.1, 0.18, 0.3]), segs))
    return path


@pytest.mark.parametrize(
    "case",
    ["missing", "format", "nocycle", "noturn", "outside", "malformed", "start_outside"],
)
def test_bad_input_one_line_exit_2_no_file(tmp_path, library, capsys, case):
    out = tmp_path / "out.csv"
    args = ["synth", "--library", str(library), "--frames", "5", "--seed", "1", "--out", str(out)]
    if case == "missing":
        args[2] = str(tmp_path / "nope.json")
    elif case == "format":
        doc = json.loads(library.read_text())
        doc["version"] = 99
        library.write_text(json.dumps(doc))
    elif case == "nocycle":
        args[2] = str(_bad_library(tmp_path))
    elif case == "noturn":
        args[2] = str(_straight_library(tmp_path))
    elif case == "outside":
        args += ["--control-points", "0,0.2,0;5,0.2,0"]
    elif case == "malformed":
        args += ["--control-points", "0,0.2;1,x,2"]
    elif case == "start_outside":
        args += ["--start", "0,-1,0"]
    rc = main(args)
    err = capsys.readouterr().err.strip()
    assert rc == 2
    assert len(err.splitlines()) == 1 and "error" in err
    assert not out.exists()


def test_default_library_is_used_without_library_option(tmp_path, capsys):
    out = tmp_path / "out.csv"
    rc = main(["synth", "--frames", "120", "--seed", "4", "--out", str(out), "--fish", "2"])
    assert rc == 0
    track = read_poses(out)
    default = read_default_library()
    ids = {s.id for s in default.segments}
    assert set(track.extra["segment_id"].astype(int)) <= ids
    # The default library is real segmented motion at its own fps and body length.
    np.testing.assert_allclose(np.diff(track.time_s[::2]), 1 / default.fps, rtol=1e-3)
    assert Tank(0.9, 0.45, 0.45).contains(track.poses[:, :3]).all()


def test_default_library_pitch_is_continuous_at_every_joint(tmp_path):
    # End to end, steered: the pitch read back from the file never jumps by more than the
    # graph's joint bound plus the largest in-segment pitch step of the library.
    out = tmp_path / "out.csv"
    rc = main(["synth", "--frames", "600", "--seed", "2", "--out", str(out), "--fish", "4",
               "--control-points", "0.3,0.2,0.1;-0.3,0.1,-0.1;0,0.3,0"])
    assert rc == 0
    track = read_poses(out)
    default = read_default_library()
    in_segment = max(np.abs(np.diff(seg.poses[:, RZ])).max() for seg in default.segments)
    fish = track.extra["fish"].astype(int)
    joints = 0
    for k in range(4):
        rz = track.poses[fish == k, RZ]
        segment = track.extra["segment_id"].astype(int)[fish == k]
        joints += int(np.count_nonzero(np.diff(segment)))
        # The file stores degrees with 4 decimals: allow that rounding.
        assert np.abs(np.diff(rz)).max() <= PITCH_JUMP_MAX_RAD + in_segment + np.radians(2e-4)
    assert joints > 100


def test_default_library_asset_is_packaged_segmented_motion():
    asset = resources.files("aquarium.assets") / DEFAULT_LIBRARY_ASSET
    assert asset.is_file()
    assert len(asset.read_bytes()) < 1_000_000
    library = read_default_library()
    assert {s.label for s in library.segments} == {"deceleration", "acceleration", "left_turn",
                                                   "right_turn"}
    assert all(s.source_file.startswith("swimmer-seed") for s in library.segments)
    # Segments are cut from one continuous track: consecutive ones share boundary frames or
    # leave a gap, never overlap.
    first = np.array([s.first_frame for s in library.segments])
    last = np.array([s.last_frame for s in library.segments])
    assert np.all(first[1:] >= last[:-1])


def test_swim_segment_synth_pipeline(tmp_path, capsys):
    # The commands a user runs to make a library from swimming and schedule fish with it.
    swim, lib, out = tmp_path / "swim.csv", tmp_path / "lib.json", tmp_path / "synth.csv"
    assert main(["swim", "--frames", "3000", "--seed", "1", "--out", str(swim)]) == 0
    assert main(["segment", str(swim), "--out", str(lib)]) == 0
    rc = main(["synth", "--library", str(lib), "--frames", "600", "--fish", "3", "--seed", "2",
               "--out", str(out), "--control-points", "0.3,0.2,0.1;-0.3,0.15,-0.1"])
    assert rc == 0
    track = read_poses(out)
    assert len(track.poses) == 1800
    assert Tank(0.9, 0.45, 0.45).contains(track.poses[:, :3]).all()
    assert "600 frames, 3 fish" in capsys.readouterr().err

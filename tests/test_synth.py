"""`aquarium synth`: output reads back; every bad input is one line, exit 2, no file."""

from __future__ import annotations

import json

import numpy as np
import pytest

from aquarium.cli import main
from aquarium.motion.library import Segment, SegmentLibrary, write_library
from aquarium.motion.synthetic_library import constructed_library, segment_poses
from aquarium.pose import read_poses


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


@pytest.mark.parametrize(
    "case",
    ["missing", "format", "nocycle", "outside", "malformed", "start_outside"],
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

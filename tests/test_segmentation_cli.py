"""``aquarium segment``: writes a library that reads back, prints a summary, fails in one line."""

from __future__ import annotations

import math

import numpy as np
import pytest

from aquarium.cli import main
from aquarium.motion.library import read_library
from aquarium.pose import HEADER, write_poses

FPS = 30.0


def _swim_track(n_bursts: int = 4) -> np.ndarray:
    """(N, 9) radians: glides of 10 frames between tail-beat bursts of 9 frames.

    Every other burst turns the fish 30 deg to its left; G moves along the heading at
    0.1 m/s while beating and slows down while gliding.
    """
    glide, burst = 10, 9
    n = glide + n_bursts * (burst + glide)
    poses = np.zeros((n, 9))
    heading_step = np.zeros(n)
    speed = np.full(n, 0.1)
    f = glide
    for k in range(n_bursts):
        # the tail flicks from side to side every frame, never straight
        beat = np.where(np.arange(burst) % 2, -15.0, 15.0)
        poses[f : f + burst, 5:9] = np.radians(beat)[:, None] * [0.4, 0.7, 1.0, 1.2]
        if k % 2:
            heading_step[f : f + burst] = math.radians(30.0) / burst
        speed[f + burst : f + burst + glide] = np.linspace(0.1, 0.05, glide)
        f += burst + glide
    poses[:, 3] = np.cumsum(heading_step)
    poses[:, 0] = np.cumsum(speed * np.cos(poses[:, 3])) / FPS
    poses[:, 2] = -np.cumsum(speed * np.sin(poses[:, 3])) / FPS
    poses[:, 1] = 0.2
    return poses


@pytest.fixture
def poses_csv(tmp_path):
    path = tmp_path / "poses.csv"
    write_poses(path, _swim_track(), fps=FPS)
    return path


def test_segment_writes_a_library_and_prints_a_summary(tmp_path, poses_csv, capsys):
    out = tmp_path / "library.json"
    assert main(["segment", str(poses_csv), "--out", str(out), "--speed-bins", "2"]) == 0
    library = read_library(out)
    labels = [s.label for s in library.segments]
    burst, turn = ["deceleration", "acceleration"], ["deceleration", "left_turn"]
    assert labels == [*burst, *turn, *burst, *turn, "deceleration"]
    assert [s.first_frame for s in library.segments] == [0, 9, 19, 28, 38, 47, 57, 66, 76]
    assert library.fps == pytest.approx(FPS, rel=1e-6)
    assert library.body_length_m == 0.2 and len(library.speed_bins) == 3
    turn = library.segments[3]
    assert np.degrees(turn.poses[-1, 3]) == pytest.approx(30.0, abs=1e-3)
    text = capsys.readouterr().out
    for label, count in [("deceleration", 5), ("acceleration", 2), ("left_turn", 2)]:
        line = next(line for line in text.splitlines() if line.startswith(label))
        assert int(line.split()[1]) == count
    assert "right_turn" in text and "speed bins (m/s)" in text
    assert f"wrote 9 segments to {out}" in text


def test_options_reach_the_rules(tmp_path, poses_csv):
    out = tmp_path / "library.json"
    # With glides of at least 13 frames the 10-frame glides are none: all four bursts are
    # consecutive. With a 40 deg merge threshold the first three merge (0 + 30 + 0 deg), the
    # fourth would bring 60 deg and starts its own run: a 30 deg change, an acceleration.
    argv = ["segment", str(poses_csv), "--out", str(out), "--merge-threshold-deg", "40"]
    assert main([*argv, "--min-glide-frames", "13", "--body-length", "0.15"]) == 0
    library = read_library(out)
    assert [s.label for s in library.segments] == ["acceleration", "acceleration"]
    assert library.body_length_m == 0.15
    # A basic threshold above every bend makes the whole track one glide.
    assert main([*argv, "--basic-threshold-deg", "30"]) == 0
    assert [s.label for s in read_library(out).segments] == ["deceleration"]


def _write(path, text):
    path.write_text(text)
    return path


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda d: d / "missing.csv", "no such file"),
        (lambda d: _write(d / "empty.csv", ""), "empty file"),
        (lambda d: _write(d / "cols.csv", "frame,time_s,gx\n0,0,0\n"), "missing column(s)"),
        (
            lambda d: _write(d / "nan.csv", ",".join(HEADER) + "\n0,0,0,0,0,0,0,nan,0,0,0\n"),
            "a0_deg is nan",
        ),
        (
            lambda d: _write(d / "one.csv", ",".join(HEADER) + "\n0,0,0,0,0,0,0,0,0,0,0\n"),
            "fewer than two distinct frames",
        ),
        (
            lambda d: _write(
                d / "bent.csv",
                ",".join(HEADER)
                + "\n"
                + "".join(f"{i},{i / 30},0,0,0,0,0,9,9,9,9\n" for i in range(9)),
            ),
            "no segment found",
        ),
    ],
)
def test_bad_input_is_one_line_exit_2_and_no_output(tmp_path, capsys, make, message):
    source = make(tmp_path)
    out = tmp_path / "library.json"
    assert main(["segment", str(source), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and str(source) in err and len(err.splitlines()) == 1
    assert not out.exists()
    assert not [p for p in tmp_path.iterdir() if p.name.startswith(".library")]


def test_unwritable_output_is_one_line(tmp_path, poses_csv, capsys):
    out = tmp_path / "no" / "library.json"
    assert main(["segment", str(poses_csv), "--out", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert "does not exist" in err and len(err.splitlines()) == 1


@pytest.mark.parametrize(
    "option", [["--min-glide-frames", "1"], ["--speed-bins", "0"], ["--body-length", "-1"]]
)
def test_bad_options_exit_2(tmp_path, poses_csv, capsys, option):
    with pytest.raises(SystemExit) as info:
        main(["segment", str(poses_csv), "--out", str(tmp_path / "l.json"), *option])
    assert info.value.code == 2
    assert option[0] in capsys.readouterr().err


def test_several_fish_are_segmented_one_by_one(tmp_path, capsys):
    one = _swim_track(2)
    n = len(one)
    frame = np.tile(np.arange(n), 2)
    path = tmp_path / "school.csv"
    fish = np.repeat(["7", "3"], n)
    write_poses(path, np.concatenate([one, one]), fps=FPS, frame=frame, extra={"fish": fish})
    out = tmp_path / "library.json"
    assert main(["segment", str(path), "--out", str(out)]) == 0
    segments = read_library(out).segments
    per_fish = {f: [(s.label, s.first_frame) for s in segments if s.fish == f] for f in "73"}
    assert per_fish["7"] == per_fish["3"] and len(per_fish["7"]) == 5
    assert [s.id for s in segments] == list(range(10))
    assert "2 fish" in capsys.readouterr().out

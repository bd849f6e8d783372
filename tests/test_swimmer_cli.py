"""``aquarium swim``: the poses.csv it writes, read back, and its one-line refusals."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

from aquarium.cli import main
from aquarium.pose import read_poses
from aquarium.swimmer.swimmer import Swimmer
from aquarium.tank import Tank


def test_one_fish_gives_one_row_per_frame_matching_the_swimmer(tmp_path):
    out = tmp_path / "poses.csv"
    argv = ["swim", "--frames", "90", "--fps", "25", "--seed", "4", "--body-length", "0.15"]
    assert main([*argv, "--out", str(out)]) == 0
    track = read_poses(out)
    assert "fish" not in track.extra
    assert np.array_equal(track.frame, np.arange(90))
    np.testing.assert_allclose(track.time_s, np.arange(90) / 25.0, atol=1e-6)
    assert track.fps == pytest.approx(25.0)
    expected = Swimmer(1, body_length=0.15, fps=25.0, seed=4).run(90)[:, 0]
    # The file holds 6 decimals of metres and 4 of degrees.
    np.testing.assert_allclose(track.poses[:, :3], expected[:, :3], atol=1e-6)
    np.testing.assert_allclose(track.poses[:, 3:], expected[:, 3:], atol=np.radians(1e-4))


def test_several_fish_add_a_fish_column_ordered_by_frame_then_fish(tmp_path):
    out = tmp_path / "school.csv"
    argv = ["swim", "--frames", "40", "--fish", "3", "--tank", "1.2x0.5x0.6", "--seed", "9"]
    assert main([*argv, "--out", str(out)]) == 0
    track = read_poses(out)
    assert list(track.extra) == ["fish"]
    assert np.array_equal(track.frame, np.repeat(np.arange(40), 3))
    assert np.array_equal(track.extra["fish"].astype(int), np.tile(np.arange(3), 40))
    expected = Swimmer(3, tank=Tank(1.2, 0.5, 0.6), seed=9).run(40).reshape(-1, 9)
    np.testing.assert_allclose(track.poses[:, :3], expected[:, :3], atol=1e-6)
    np.testing.assert_allclose(track.poses[:, 3:], expected[:, 3:], atol=np.radians(1e-4))


def test_the_same_arguments_write_the_same_bytes(tmp_path):
    a, b = tmp_path / "a.csv", tmp_path / "b.csv"
    for out in (a, b):
        assert (
            main(["swim", "--frames", "30", "--fish", "2", "--seed", "1", "--out", str(out)]) == 0
        )
    assert a.read_bytes() == b.read_bytes()


@pytest.mark.parametrize(
    ("args", "names"),
    [
        (["--frames", "0"], "--frames"),
        (["--frames", "ten"], "--frames"),
        (["--fps", "5"], "--fps"),
        (["--fps", "-30"], "--fps"),
        (["--seed", "-1"], "--seed"),
        (["--body-length", "0"], "--body-length"),
        (["--tank", "1x2"], "--tank"),
        (["--tank", "0.3x0.3x0.3"], "too small"),
        (["--body-length", "0.4"], "too small"),
        (["--fish", "0"], "--fish"),
    ],
)
def test_bad_arguments_are_refused_in_one_line_and_write_nothing(tmp_path, capsys, args, names):
    out = tmp_path / "poses.csv"
    assert main(["swim", *args, "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("aquarium swim: error: ")
    assert names in err
    assert not out.exists() and list(tmp_path.iterdir()) == []


def test_an_unwritable_output_is_refused_in_one_line(tmp_path, capsys):
    out = tmp_path / "missing" / "poses.csv"
    assert main(["swim", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "does not exist" in err


def test_the_installed_command_exits_2_without_a_traceback(tmp_path):
    done = subprocess.run(
        [
            sys.executable,
            "-P",  # the installed package, not the checkout in the working directory
            "-m",
            "aquarium.cli",
            "swim",
            "--tank",
            "0.1x0.1x0.1",
            "--out",
            str(tmp_path / "p.csv"),
        ],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 2
    assert "Traceback" not in done.stderr and done.stderr.count("\n") == 1

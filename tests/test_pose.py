"""poses.csv round trips and rejects bad files with one clear line."""

from __future__ import annotations

import numpy as np
import pytest

from aquarium.errors import AquariumError
from aquarium.pose import HEADER, body_rotation, read_poses, write_poses


def test_round_trip_keeps_values_and_extra_columns(tmp_path, rng):
    poses = rng.uniform(-1, 1, size=(25, 9))
    path = tmp_path / "poses.csv"
    write_poses(path, poses, fps=30.0, extra={"fish": np.zeros(25, dtype=int)})
    track = read_poses(path)
    np.testing.assert_allclose(track.poses[:, :3], poses[:, :3], atol=1e-6)
    np.testing.assert_allclose(np.degrees(track.poses[:, 3:]), np.degrees(poses[:, 3:]), atol=1e-4)
    np.testing.assert_allclose(track.time_s, np.arange(25) / 30.0, atol=1e-6)
    assert track.fps == pytest.approx(30.0, rel=1e-4)
    assert list(track.extra) == ["fish"] and set(track.extra["fish"]) == {"0"}
    header = path.read_text().splitlines()[0]
    assert header == ",".join([*HEADER, "fish"])


def test_file_angles_are_degrees(tmp_path):
    poses = np.zeros((1, 9))
    poses[0, 3] = np.pi / 2
    path = tmp_path / "p.csv"
    write_poses(path, poses, fps=10)
    row = path.read_text().splitlines()[1].split(",")
    assert float(row[HEADER.index("ry_deg")]) == pytest.approx(90.0)


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("", "empty file"),
        (",".join(HEADER) + "\n", "no rows"),
        ("frame,time_s,gx,gy,gz\n0,0,0,0,0\n", "missing column(s) ry_deg"),
        (",".join(HEADER) + "\n0,0,0,0,0,0,0,x,0,0,0\n", "a0_deg is not a number"),
        (",".join(HEADER) + "\n0,0,0,0,0,0,0,nan,0,0,0\n", "a0_deg is nan"),
        (",".join(HEADER) + "\n0,0,0,0,0,0,0\n", "fields"),
    ],
)
def test_bad_files_fail_with_one_line(tmp_path, text, message):
    path = tmp_path / "bad.csv"
    path.write_text(text)
    with pytest.raises(AquariumError) as info:
        read_poses(path)
    assert message in str(info.value)
    assert str(path) in str(info.value) and "\n" not in str(info.value)


def test_missing_file_is_named(tmp_path):
    with pytest.raises(AquariumError, match="no such file"):
        read_poses(tmp_path / "nope.csv")


def test_failed_write_leaves_no_file(tmp_path):
    path = tmp_path / "out.csv"
    with pytest.raises(ValueError):
        write_poses(path, np.zeros((3, 9)), fps=30, extra={"fish": [0, 1]})
    assert list(tmp_path.iterdir()) == []


def test_heading_and_pitch_conventions():
    # +ry turns the nose (+x) towards -z; +rz lifts it towards +y.
    nose = np.array([1.0, 0.0, 0.0])
    np.testing.assert_allclose(body_rotation(np.pi / 2, 0.0) @ nose, [0, 0, -1], atol=1e-12)
    np.testing.assert_allclose(body_rotation(0.0, np.pi / 2) @ nose, [0, 1, 0], atol=1e-12)


def test_written_file_has_ordinary_permissions(tmp_path):
    import os

    path = tmp_path / "p.csv"
    write_poses(path, np.zeros((2, 9)), fps=30)
    mask = os.umask(0)
    os.umask(mask)
    assert path.stat().st_mode & 0o777 == 0o666 & ~mask

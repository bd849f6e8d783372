"""OBJ export and the ``aquarium model`` command: files read back, errors in one line."""

from __future__ import annotations

import numpy as np
import pytest

from aquarium.body import FishModel, FishShape, joint_positions
from aquarium.cli import main
from aquarium.commands.model import parse_pose


def _read_obj(path):
    records = {"v": [], "vt": [], "vn": [], "f": []}
    for line in path.read_text(encoding="utf-8").splitlines():
        if not line or line.startswith("#"):
            continue
        key, *rest = line.split()
        records[key].append(rest)
    v = np.array(records["v"], dtype=np.float64)
    vt = np.array(records["vt"], dtype=np.float64)
    vn = np.array(records["vn"], dtype=np.float64)
    faces = np.array([[int(c.split("/")[0]) for c in f] for f in records["f"]]) - 1
    return v, vt, vn, faces


def test_model_command_writes_a_readable_obj(tmp_path, capsys):
    out = tmp_path / "fish.obj"
    code = main(["model", "--pose", "a0=10,a1=10,a2=10,a3=10", "--out", str(out), "--level", "1"])
    assert code == 0
    v, vt, vn, faces = _read_obj(out)
    mesh = FishModel().mesh(1)
    assert len(v) == len(vt) == len(vn) == mesh.n_vertices
    assert len(faces) == mesh.n_triangles and faces.min() == 0 and faces.max() < len(v)
    np.testing.assert_allclose(np.linalg.norm(vn, axis=1), 1.0, atol=1e-5)
    # The tail bends to -z and the snout stays at (2L/7, 0, 0).
    pose = parse_pose("a0=10,a1=10,a2=10,a3=10")
    joints = joint_positions(pose[None], 0.2)[0]
    np.testing.assert_allclose(v[0], joints[0], atol=1e-6)
    assert v[:, 2].min() < joints[-1, 2] < 0
    assert "wrote" in capsys.readouterr().out


def test_model_command_takes_position_heading_and_length(tmp_path):
    out = tmp_path / "fish.obj"
    assert (
        main(["model", "--pose", "gx=0.1, gy=0.2, ry=90", "--length", "0.1", "--out", str(out)])
        == 0
    )
    v, *_ = _read_obj(out)
    shape = FishShape(length=0.1)
    np.testing.assert_allclose(v[0], [0.1, 0.2, -2 / 7 * shape.length], atol=1e-6)


def test_parse_pose_units_and_defaults():
    pose = parse_pose("gz=-0.05,rz=30,a3=-12")
    np.testing.assert_allclose(pose, [0, 0, -0.05, 0, np.radians(30), 0, 0, 0, np.radians(-12)])
    np.testing.assert_array_equal(parse_pose(""), np.zeros(9))


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--pose", "a7=10"], "unknown key 'a7'"),
        (["--pose", "a0=ten"], "a0 is not a number: 'ten'"),
        (["--pose", "a0"], "expected KEY=VALUE"),
        (["--pose", "a0=1,a0=2"], "given twice"),
        (["--pose", "ry=nan"], "must be finite"),
        (["--length", "-1"], "--length"),
        (["--level", "9"], "--level"),
    ],
)
def test_model_command_rejects_bad_input_in_one_line(tmp_path, capsys, args, message):
    out = tmp_path / "fish.obj"
    assert main(["model", "--out", str(out), *args]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1 and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []


def test_model_command_rejects_an_unwritable_path(tmp_path, capsys):
    out = tmp_path / "missing" / "fish.obj"
    assert main(["model", "--out", str(out)]) == 2
    err = capsys.readouterr().err
    assert "does not exist" in err and err.count("\n") == 1
    assert not out.parent.exists()

"""``aquarium groundtruth``: the recording's files read back, its fish where the truth says,
its geometry checked independently of the renderer, determinism and one-line refusals."""

from __future__ import annotations

import math

import cv2
import numpy as np
import pytest
from video_frames import decode_video

from aquarium.body.shape import FishShape
from aquarium.body.skeleton import JOINT_STATIONS, joint_positions
from aquarium.cli import main
from aquarium.extract.calibration import read_calibration
from aquarium.groundtruth import lab, skin
from aquarium.groundtruth.fish import TruthFish, fish_quads, midline
from aquarium.groundtruth.inspect import FOUND, TRUTH, ZOOM, write_frames
from aquarium.groundtruth.raster import draw_quads
from aquarium.groundtruth.recording import (
    OUTPUTS,
    SIDE_MARGIN,
    TOP_MARGIN,
    Recording,
    render_frame,
)
from aquarium.pose import body_rotation, read_poses, write_poses
from aquarium.swimmer.swimmer import Swimmer
from aquarium.tank import Tank
from aquarium.views import OrthoView

SIZE = (320, 240)
FRAMES = 10
LENGTH = 0.2
FPS = 25.0


def _record(tmp_path, poses, name="rec", *extra):
    csv = tmp_path / f"{name}.csv"
    write_poses(csv, poses, fps=FPS)
    out = tmp_path / name
    size = f"{SIZE[0]}x{SIZE[1]}"
    argv = ["groundtruth", "--poses", str(csv), "--out", str(out), "--size", size, *extra]
    return main(argv), csv, out


@pytest.fixture(scope="module")
def swum(tmp_path_factory):
    """A short recording of a swum track: (input poses (F, 9), the recording's folder)."""
    tmp_path = tmp_path_factory.mktemp("swum")
    poses = Swimmer(1, body_length=LENGTH, fps=FPS, seed=5).run(FRAMES)[:, 0]
    code, _, out = _record(tmp_path, poses, "rec", "--seed", "3")
    assert code == 0
    return poses, out


def test_the_four_files_are_written_and_read_back(swum):
    poses, out = swum
    assert sorted(p.name for p in out.iterdir()) == sorted(OUTPUTS)
    for name in ("top.mp4", "side.mp4"):
        video = decode_video(out / name)
        assert video.shape == (FRAMES, SIZE[1], SIZE[0], 3)
    calib = read_calibration(out / "calib.json")
    tank = Tank()
    assert calib.tank == tank
    assert calib.top == OrthoView.fit_tank("top", SIZE, tank, margin=TOP_MARGIN)
    assert calib.side == OrthoView.fit_tank("front", SIZE, tank, margin=SIDE_MARGIN)
    truth = read_poses(out / "truth.csv")
    assert np.array_equal(truth.frame, np.arange(FRAMES))
    np.testing.assert_allclose(truth.time_s, np.arange(FRAMES) / FPS, atol=1e-6)
    # The file holds 6 decimals of metres and 4 of degrees.
    np.testing.assert_allclose(truth.poses[:, :3], poses[:, :3], atol=1e-6)
    np.testing.assert_allclose(truth.poses[:, 3:], poses[:, 3:], atol=np.radians(1e-4))


def test_the_fish_is_darker_than_the_water_where_the_truth_says_it_is(swum):
    poses, out = swum
    calib = read_calibration(out / "calib.json")
    fish = TruthFish(length=LENGTH)
    # The skin's brightest colour against the water's darkest (its floor under the vignette):
    # a threshold halfway between them leaves room for blur, noise and compression.
    brightest_fish = max(skin.BELLY.max(), skin.FINS.max())
    darkest_water = min(lab.FLOOR.min() * (1 - 0.07 - 0.04), lab.WATER_BOTTOM.min())
    threshold = (brightest_fish + darkest_water) / 2
    stations = np.linspace(0.05, 1.0, 40)
    for view, name, extent in (
        (calib.top, "top.mp4", fish.width),
        (calib.side, "side.mp4", fish.height),
    ):
        video = decode_video(out / name).mean(axis=-1)
        # Stations where the body is at least 4 pixels across, so the blur keeps its middle.
        wide = stations[extent(stations) * view.pixels_per_metre >= 4.0]
        assert len(wide) > 20
        for f in range(FRAMES):
            line = midline(poses[f], LENGTH, wide).points[0]
            col, row = np.floor(view.project(line)).astype(int).T
            assert np.all(video[f, row, col] < threshold), (name, f)
        # Water: every pixel of the tank's inner part further than 1.5 L from G (the caudal
        # fin's tip is 0.95 L behind it).
        inner = view.project(np.array([[-0.3, 0.1, -0.15], [0.3, 0.35, 0.15]]))
        (c0, r0), (c1, r1) = np.sort(inner, axis=0).astype(int)
        for f in range(FRAMES):
            g = poses[f, :3]
            centre = view.project(g)
            rows, cols = np.mgrid[r0:r1, c0:c1]
            away = np.hypot(cols - centre[0], rows - centre[1]) > 1.5 * LENGTH * (
                view.pixels_per_metre
            )
            assert np.all(video[f, r0:r1, c0:c1][away] > threshold), (name, f)


def test_the_midline_passes_through_the_joints_and_its_chords_carry_the_pose(rng):
    poses = np.column_stack(
        [
            rng.uniform(-0.3, 0.3, 20),
            rng.uniform(0.1, 0.3, 20),
            rng.uniform(-0.1, 0.1, 20),
            rng.uniform(-np.pi, np.pi, 20),
            rng.uniform(-0.5, 0.5, 20),
            rng.uniform(-0.6, 0.6, (20, 4)),
        ]
    )
    line = midline(poses, LENGTH, JOINT_STATIONS)
    joints = line.points  # (K, 6, 3): the midline at the joint stations
    np.testing.assert_allclose(joints[:, 1], poses[:, :3], atol=1e-12)  # G is joint 2
    chords = np.diff(joints, axis=1)  # snout -> tail
    lengths = np.linalg.norm(chords, axis=-1)
    expected = np.broadcast_to(LENGTH * np.diff(JOINT_STATIONS), lengths.shape)
    np.testing.assert_allclose(lengths, expected, rtol=1e-12)
    # Heading and pitch from the head chord (joint 2 -> snout), by the pose's definition
    # (R_y(ry) R_z(rz) maps the fish's +x to the world).
    nose = -chords[:, 0] / lengths[:, :1]
    np.testing.assert_allclose(np.arctan2(-nose[:, 2], nose[:, 0]), poses[:, 3], atol=1e-9)
    np.testing.assert_allclose(np.arcsin(nose[:, 1]), poses[:, 4], atol=1e-9)
    # Bends: the signed angle from chord k to chord k + 1 about the fish's up axis, positive
    # when the tail turns to the fish's left.
    up = body_rotation(poses[:, 3], poses[:, 4])[:, :, 1]
    a, b = chords[:, :-1], chords[:, 1:]
    turn = -np.einsum("kjc,kc->kj", np.cross(a, b), up)
    bends = np.arctan2(turn, np.einsum("kjc,kjc->kj", a, b))
    np.testing.assert_allclose(bends, poses[:, 5:], atol=1e-9)
    # Between the joints the midline curves: a bent fish's midline leaves its chords.
    half = midline(poses, LENGTH, (JOINT_STATIONS[2:4].mean(),)).points[:, 0]
    off_chord = np.linalg.norm(half - (joints[:, 2] + joints[:, 3]) / 2, axis=-1)
    assert np.all(off_chord[np.abs(poses[:, 6]) > 0.2] > 1e-5)


def test_the_profiles_peak_where_declared_and_are_not_the_extractor_model():
    fish = TruthFish(length=LENGTH)
    s = np.linspace(0.0, 1.0, 10001)
    width, height = fish.width(s), fish.height(s)
    assert s[np.argmax(width)] == pytest.approx(fish.widest_at, abs=1e-4)
    assert s[np.argmax(height)] == pytest.approx(fish.tallest_at, abs=1e-4)
    assert width.max() == pytest.approx(fish.max_width * LENGTH, rel=1e-6)
    assert width[0] == 0 and height[0] == 0
    assert width[-1] == pytest.approx(fish.peduncle_width * fish.max_width * LENGTH)
    # Unlike the extractor's carp: its profile, scaled to the same maximum, differs by more
    # than 10 % of the maximum somewhere along the body.
    carp = FishShape(length=LENGTH)
    carp_width = carp.width(s) / carp.max_width * width.max()
    assert np.abs(width - carp_width).max() > 0.1 * width.max()


@pytest.mark.parametrize("heading_deg", [0.0, 35.0, 120.0, -70.0])
def test_a_straight_fish_silhouette_lies_on_its_truth(heading_deg):
    """The fish drawn in one flat colour, so each pixel holds its coverage: the top
    silhouette's principal axis is the heading and its centroid lies on the body axis (the fish
    is symmetric about it); at heading 0 the silhouette spans from the caudal fin's tip to the
    snout in both views."""
    fish = TruthFish(length=LENGTH)
    ry = math.radians(heading_deg)
    pose = np.array([0.05, 0.2, -0.02, ry, 0.0, 0.0, 0.0, 0.0, 0.0])
    rec = Recording.of(pose[None, None], FPS, Tank(), (640, 480), fish)
    quads = fish_quads(pose, fish)
    white = np.ones((len(quads.s), 3), np.float32)
    coverage = []
    for view in (rec.top, rec.side):
        image = np.zeros((480, 640, 3), np.float32)
        draw_quads(image, view, quads, white)
        coverage.append(image[..., 0])
    top, side = coverage
    m = cv2.moments(top)
    axis = 0.5 * math.atan2(2 * m["mu11"], m["mu20"] - m["mu02"])
    expected = -ry  # image rows grow with z: a heading towards -z points up the image
    assert abs(math.remainder(axis - expected, math.pi)) < math.radians(0.5)
    # Moments put pixel (c, r) at (c, r); its centre is at (c + 0.5, r + 0.5) (views.py).
    centroid = np.array([m["m10"], m["m01"]]) / m["m00"] + 0.5
    offset = centroid - rec.top.project(pose[:3])
    across = offset[0] * math.sin(expected) - offset[1] * math.cos(expected)
    # Supersampling 4x places each edge within an eighth of a pixel.
    assert abs(across) < 0.125
    if heading_deg == 0.0:
        snout = pose[0] + 2 / 7 * LENGTH
        tip = pose[0] - 5 / 7 * LENGTH - fish.caudal_length * LENGTH
        for view, image in ((rec.top, top), (rec.side, side)):
            cols = np.flatnonzero(image.max(axis=0) > 0)
            ends = view.project(np.array([[tip, 0.2, -0.02], [snout, 0.2, -0.02]]))[:, 0]
            # Any coverage at all marks a pixel: the ends lie inside the first and last.
            assert cols[0] <= ends[0] < cols[0] + 1
            assert cols[-1] <= ends[1] < cols[-1] + 1


def test_the_same_seed_gives_the_same_bytes(tmp_path):
    poses = Swimmer(1, body_length=LENGTH, fps=FPS, seed=2).run(4)[:, 0]
    runs = [
        _record(tmp_path, poses, name, "--seed", seed)
        for name, seed in (("a", "7"), ("b", "7"), ("c", "8"))
    ]
    assert all(code == 0 for code, _, _ in runs)
    (_, _, a), (_, _, b), (_, _, c) = runs
    for name in OUTPUTS:
        assert (a / name).read_bytes() == (b / name).read_bytes(), name
    assert (a / "top.mp4").read_bytes() != (c / "top.mp4").read_bytes()


def _one_line_refusal(capsys, argv, *needles):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    for needle in needles:
        assert needle in err
    return err


def test_a_bad_poses_file_is_one_line_and_nothing_is_written(tmp_path, capsys):
    bad = tmp_path / "bad.csv"
    bad.write_text("frame,time_s,gx\n0,0,0\n")
    out = tmp_path / "rec"
    _one_line_refusal(
        capsys, ["groundtruth", "--poses", str(bad), "--out", str(out)], "bad.csv", "missing column"
    )
    assert not out.exists()


def test_gaps_and_a_fish_outside_the_tank_are_refused(tmp_path, capsys):
    poses = Swimmer(1, body_length=LENGTH, fps=FPS, seed=2).run(4)[:, 0]
    gappy = tmp_path / "gappy.csv"
    write_poses(gappy, poses, fps=FPS, frame=np.array([0, 1, 3, 4]))
    out = tmp_path / "rec"
    _one_line_refusal(
        capsys,
        ["groundtruth", "--poses", str(gappy), "--out", str(out)],
        "gappy.csv",
        "consecutive",
        "frame 1",
    )
    outside = poses.copy()
    outside[2, 1] = 0.6  # above the water (the tank is 0.45 m high)
    out_csv = tmp_path / "outside.csv"
    write_poses(out_csv, outside, fps=FPS)
    _one_line_refusal(
        capsys,
        ["groundtruth", "--poses", str(out_csv), "--out", str(out)],
        "outside.csv",
        "frame 2",
        "outside the tank",
    )
    assert not out.exists()


def test_an_unwritable_folder_is_one_line(tmp_path, capsys):
    poses = Swimmer(1, body_length=LENGTH, fps=FPS, seed=2).run(4)[:, 0]
    csv = tmp_path / "p.csv"
    write_poses(csv, poses, fps=FPS)
    missing = tmp_path / "no" / "such"
    _one_line_refusal(
        capsys, ["groundtruth", "--poses", str(csv), "--out", str(missing)], "does not exist"
    )
    a_file = tmp_path / "file"
    a_file.write_text("x")
    _one_line_refusal(
        capsys, ["groundtruth", "--poses", str(csv), "--out", str(a_file)], "not a folder"
    )
    _one_line_refusal(
        capsys,
        ["groundtruth", "--poses", str(csv), "--out", str(tmp_path / "r"), "--noise", "-1"],
        "--noise",
    )
    assert sorted(p.name for p in tmp_path.iterdir()) == ["file", "p.csv"]


def test_a_failure_while_rendering_leaves_nothing(tmp_path, monkeypatch):
    from aquarium.groundtruth import recording

    poses = Swimmer(1, body_length=LENGTH, fps=FPS, seed=2).run(6)[:, 0]
    calls = []

    def failing(*args):
        calls.append(1)
        if len(calls) == 3:
            raise RuntimeError("disk full")
        return render_frame(*args)

    monkeypatch.setattr(recording, "render_frame", failing)
    existing = tmp_path / "existing"
    existing.mkdir()
    for out in (tmp_path / "new", existing):
        csv = tmp_path / "p.csv"
        write_poses(csv, poses, fps=FPS)
        calls.clear()
        with pytest.raises(RuntimeError, match="disk full"):
            main(["groundtruth", "--poses", str(csv), "--out", str(out), "--size", "64x48"])
    assert not (tmp_path / "new").exists()
    assert list(existing.iterdir()) == []


def test_inspection_pictures_show_both_skeletons_where_they_are(swum, tmp_path):
    poses, out = swum
    calib = read_calibration(out / "calib.json")
    views = {"top": calib.top, "side": calib.side}
    found = poses[3].copy()
    found[0] += 0.03  # 3 cm along +x: 20 pixels in the top view
    truth = {f: poses[f] for f in range(FRAMES)}
    (path,) = write_frames(out, tmp_path, views, truth, {3: found}, [3], LENGTH, "worst")
    assert path == tmp_path / "worst-00003.png"
    picture = cv2.imread(str(path))[..., ::-1].astype(int)
    top_half = int(np.ceil(0.8 * LENGTH * calib.top.pixels_per_metre)) + 8
    side_half = int(np.ceil(0.8 * LENGTH * calib.side.pixels_per_metre)) + 8
    assert picture.shape == (
        2 * max(top_half, side_half) * ZOOM,
        2 * (top_half + side_half) * ZOOM,
        3,
    )
    # The snout dots, in the top panel: the truth's green, the extraction's red.
    middle = joint_positions(poses[3][None], LENGTH)[0].mean(axis=0)
    origin = np.floor(calib.top.project(middle)) - top_half
    for pose, colour in ((poses[3], TRUTH), (found, FOUND)):
        snout = joint_positions(pose[None], LENGTH)[0, 0]
        col, row = ((calib.top.project(snout) - origin) * ZOOM).astype(int)
        np.testing.assert_allclose(picture[row, col], colour, atol=40)


def test_several_fish_are_all_drawn_and_the_truth_keeps_the_fish_column(tmp_path):
    poses = Swimmer(2, body_length=LENGTH, fps=FPS, seed=11).run(3)  # (3, 2, 9)
    csv = tmp_path / "school.csv"
    frame = np.repeat(np.arange(3), 2)
    write_poses(
        csv, poses.reshape(-1, 9), fps=FPS, frame=frame, extra={"fish": np.tile(np.arange(2), 3)}
    )
    out = tmp_path / "rec"
    assert (
        main(
            [
                "groundtruth",
                "--poses",
                str(csv),
                "--out",
                str(out),
                "--size",
                "320x240",
                "--noise",
                "0",
            ]
        )
        == 0
    )
    truth = read_poses(out / "truth.csv")
    assert np.array_equal(truth.frame, frame)
    assert np.array_equal(truth.extra["fish"].astype(int), np.tile(np.arange(2), 3))
    calib = read_calibration(out / "calib.json")
    top = decode_video(out / "top.mp4").mean(axis=-1)
    for f in range(3):
        for k in range(2):
            # G is on the back near the widest station: the top view sees the back's colour
            # there, far darker than the darkest water.
            col, row = np.floor(calib.top.project(poses[f, k, :3])).astype(int)
            assert top[f, row, col] < (skin.BACK.max() + lab.WATER_BOTTOM.min()) / 2

"""Segmentation rules (paper 4.1) on constructed tracks whose answers are known by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest

from aquarium.errors import AquariumError
from aquarium.motion.segmentation import (
    SegmentationRules,
    Span,
    basic_postures,
    continuous_heading,
    glide_spans,
    horizontal_speed,
    relative_poses,
    segment_track,
    speed_bin_edges,
    split_piece,
    true_runs,
    vibration_spans,
)
from aquarium.pose import PoseTrack, read_poses, write_poses

RULES = SegmentationRules()  # 4 deg, 15 deg, 4 glide frames


def poses_from_pattern(pattern: str, heading_deg=None) -> np.ndarray:
    """(N, 9) radians: 'P' frames straight, 'V' frames bent 10 deg at every joint.

    ``heading_deg`` (N,) sets ry per frame (default 0). Spaces in ``pattern`` are ignored.
    """
    pattern = pattern.replace(" ", "")
    poses = np.zeros((len(pattern), 9))
    bent = np.array([c == "V" for c in pattern])
    poses[bent, 5:9] = math.radians(10.0)
    if heading_deg is not None:
        poses[:, 3] = np.radians(heading_deg)
    return poses


def heading_ramp(n: int, turns: dict[tuple[int, int], float]) -> np.ndarray:
    """(n,) heading in degrees: 0, then ``turns[(a, b)]`` degrees added linearly over a..b."""
    heading = np.zeros(n)
    for (a, b), degrees in turns.items():
        ramp = np.clip((np.arange(n) - a) / (b - a), 0.0, 1.0)
        heading += degrees * ramp
    return heading


def track_of(poses: np.ndarray, fps: float = 30.0, first_frame: int = 0, fish=None) -> PoseTrack:
    frame = first_frame + np.arange(len(poses))
    extra = {} if fish is None else {"fish": np.asarray(fish)}
    return PoseTrack(poses=poses, time_s=frame / fps, frame=frame, extra=extra)


# ---------------------------------------------------------------------------- rule 1: P frames


@pytest.mark.parametrize("joint", [0, 1, 2, 3])
def test_basic_posture_threshold_is_inclusive_at_every_joint(joint):
    bends_deg = np.zeros((5, 4))
    bends_deg[:, joint] = [0.0, 3.9, 4.0, -4.0, 4.001]
    poses = np.zeros((5, 9))
    poses[:, 5:9] = np.radians(bends_deg)
    np.testing.assert_array_equal(basic_postures(poses, 4.0), [True, True, True, True, False])


def test_threshold_survives_the_csv_round_trip(tmp_path):
    # 4.0000 deg in the file must still be a basic posture after degrees -> radians -> degrees.
    poses = np.zeros((3, 9))
    poses[:, 5:9] = np.radians([[4.0, 4.0, -4.0, 4.0], [0.0, 0.0, 0.0, 4.0001], [1, 2, 3, 4]])
    path = tmp_path / "poses.csv"
    write_poses(path, poses, fps=30)
    track = read_poses(path)
    np.testing.assert_array_equal(basic_postures(track.poses, 4.0), [True, False, True])


def test_true_runs_known_answer():
    mask = np.array([1, 1, 0, 1, 0, 0, 1, 1, 1], dtype=bool)
    np.testing.assert_array_equal(true_runs(mask), [[0, 1], [3, 3], [6, 8]])
    assert true_runs(np.zeros(4, dtype=bool)).shape == (0, 2)
    np.testing.assert_array_equal(true_runs(np.ones(3, dtype=bool)), [[0, 2]])


# ------------------------------------------------------------------- rule 2: glides (decelerations)


def test_glide_needs_min_glide_frames_basic_frames():
    is_basic = basic_postures(poses_from_pattern("PPPP VV PPP V PPPPP"), 4.0)
    np.testing.assert_array_equal(glide_spans(is_basic, 4), [[0, 3], [10, 14]])
    np.testing.assert_array_equal(glide_spans(is_basic, 3), [[0, 3], [6, 8], [10, 14]])


# ------------------------------------------------------------------------- rule 3: vibrations


def test_vibration_runs_from_last_p_before_to_first_p_after():
    #                                        0 1 2 3 4 5 6 7 8 9 10
    is_basic = basic_postures(poses_from_pattern("V V P P V V V P P V V"), 4.0)
    # the non-P runs touching the ends have no P on one side: no vibration
    np.testing.assert_array_equal(vibration_spans(is_basic), [[3, 7]])


def test_non_basic_frames_at_the_ends_belong_to_no_segment():
    spans = split_piece(poses_from_pattern("VVV PPPPP VV"), RULES)
    assert spans == [Span(3, 7, "deceleration")]


# ----------------------------------------------- rule 4: consecutive vibrations (short glides)


def test_short_glide_makes_vibrations_consecutive_and_no_deceleration():
    #          0-4    5,6  7,8  9,10  11-15
    pattern = "PPPPP  VV   PP   VV    PPPPP"
    spans = split_piece(poses_from_pattern(pattern), RULES)
    # Vibration 1 is 4..7, vibration 2 is 8..11; the P run between them, 7..8, is two frames,
    # shorter than 4: the vibrations are consecutive and merge, and 7..8 is no deceleration.
    assert spans == [
        Span(0, 4, "deceleration"),
        Span(4, 11, "acceleration"),
        Span(11, 15, "deceleration"),
    ]


def test_glide_of_exactly_min_frames_separates_vibrations():
    #          0-3   4   5-8   9   10-13
    pattern = "PPPP  V   PPPP  V   PPPP"
    spans = split_piece(poses_from_pattern(pattern), RULES)
    assert spans == [
        Span(0, 3, "deceleration"),
        Span(3, 5, "acceleration"),
        Span(5, 8, "deceleration"),
        Span(8, 10, "acceleration"),
        Span(10, 13, "deceleration"),
    ]


# ----------------------------------------------------------------------------- rule 5: merges

# Three vibrations 4..6, 6..8, 8..10 (single P frames between them), then a glide.
THREE_VIBRATIONS = "PPPPP V P V P V PPPP"


def _three_vibrations(turn_each_deg: float) -> np.ndarray:
    n = len(THREE_VIBRATIONS.replace(" ", ""))
    heading = heading_ramp(
        n, {(4, 6): turn_each_deg, (6, 8): turn_each_deg, (8, 10): turn_each_deg}
    )
    return poses_from_pattern(THREE_VIBRATIONS, heading)


def test_merge_stops_when_the_next_vibration_would_reach_the_threshold():
    # 6 + 6 = 12 < 15 merges; 18 would not: the third vibration starts a run of its own.
    spans = split_piece(_three_vibrations(6.0), RULES)
    assert spans == [
        Span(0, 4, "deceleration"),
        Span(4, 8, "acceleration"),
        Span(8, 10, "acceleration"),
        Span(10, 13, "deceleration"),
    ]


def test_heading_change_exactly_at_the_threshold_does_not_merge():
    # Each pair of neighbours turns 7.5 + 7.5 = 15 deg, not below 15: nothing merges.
    spans = split_piece(_three_vibrations(7.5), RULES)
    vibrations = [s for s in spans if s.label != "deceleration"]
    assert vibrations == [
        Span(4, 6, "acceleration"),
        Span(6, 8, "acceleration"),
        Span(8, 10, "acceleration"),
    ]


def test_small_turns_all_merge_into_one_acceleration():
    spans = split_piece(_three_vibrations(4.0), RULES)
    assert [s for s in spans if s.label != "deceleration"] == [Span(4, 10, "acceleration")]


def test_turn_then_turn_back_is_not_merged_into_an_acceleration():
    # +20 then -10: the extended run would change only 10 deg, but the first vibration is a
    # turn by itself and is never extended (module docstring, rule 5).
    n = len(THREE_VIBRATIONS.replace(" ", ""))
    heading = heading_ramp(n, {(4, 6): 20.0, (6, 8): -10.0})
    spans = split_piece(poses_from_pattern(THREE_VIBRATIONS, heading), RULES)
    assert [s for s in spans if s.label != "deceleration"] == [
        Span(4, 6, "left_turn"),
        Span(6, 10, "acceleration"),
    ]


# ----------------------------------------------------------------------------- rule 6: labels


@pytest.mark.parametrize(
    ("turn_deg", "label"),
    [
        (25.0, "left_turn"),
        (-25.0, "right_turn"),
        (14.0, "acceleration"),
        (-14.0, "acceleration"),
        (15.0, "left_turn"),
        (-15.0, "right_turn"),
    ],
)
def test_vibration_label_from_heading_change(turn_deg, label):
    pattern = "PPPP VVVVV PPPP"
    heading = heading_ramp(13, {(3, 9): turn_deg})
    spans = split_piece(poses_from_pattern(pattern, heading), RULES)
    assert spans[1] == Span(3, 9, label)


def test_turn_across_plus_minus_180_uses_wrapped_differences():
    # Heading 170 -> 200 deg, written wrapped as 170 .. -160: a 30 deg left turn, not -330.
    pattern = "PPPP VVVVV PPPP"
    heading = 170.0 + heading_ramp(13, {(3, 9): 30.0})
    wrapped = (heading + 180.0) % 360.0 - 180.0
    assert wrapped.min() < 0 < wrapped.max()
    spans = split_piece(poses_from_pattern(pattern, wrapped), RULES)
    assert spans[1] == Span(3, 9, "left_turn")
    np.testing.assert_allclose(np.degrees(continuous_heading(np.radians(wrapped))), heading)


# ------------------------------------------------------------------ segments of a whole track


def test_segments_share_boundary_frames_and_keep_source_frame_numbers():
    pattern = "PPPPP VV P VV PPPPP VVV PPPP"
    n = len(pattern.replace(" ", ""))
    heading = heading_ramp(n, {(14, 18): -40.0})
    library = segment_track(
        track_of(poses_from_pattern(pattern, heading), first_frame=100), "capture/poses.csv"
    )
    got = [(s.label, s.first_frame, s.last_frame) for s in library.segments]
    assert got == [
        ("deceleration", 100, 104),
        ("acceleration", 104, 110),
        ("deceleration", 110, 114),
        ("right_turn", 114, 118),
        ("deceleration", 118, 121),
    ]
    for a, b in zip(library.segments[:-1], library.segments[1:], strict=True):
        assert a.last_frame == b.first_frame
        assert a.v_end == b.v_begin
    assert [s.id for s in library.segments] == list(range(5))
    assert {s.source_file for s in library.segments} == {"poses.csv"}
    assert all(len(s.poses) == s.n_frames for s in library.segments)


def test_relative_poses_match_an_independent_rotation():
    rng = np.random.default_rng(7)
    n = 12
    ry0 = math.radians(130.0)
    local = np.zeros((n, 9))
    local[:, 0] = np.linspace(0, 0.12, n)  # forward
    local[:, 1] = rng.uniform(-0.01, 0.01, n)  # up
    local[:, 2] = rng.uniform(-0.02, 0.02, n)  # to the right (+z at heading 0)
    local[:, 3] = np.radians(np.linspace(0, 80, n))  # turning left across 180 deg
    local[:, 4:] = rng.uniform(-0.1, 0.1, (n, 5))
    local[0, :4] = 0.0
    g0 = np.array([0.1, 0.2, -0.05])
    c, s = math.cos(ry0), math.sin(ry0)
    world = local.copy()
    # R_y(ry0) applied to (x, y, z) written out: (c x + s z, y, -s x + c z)
    world[:, 0] = g0[0] + c * local[:, 0] + s * local[:, 2]
    world[:, 1] = g0[1] + local[:, 1]
    world[:, 2] = g0[2] - s * local[:, 0] + c * local[:, 2]
    world[:, 3] = (ry0 + local[:, 3] + math.pi) % (2 * math.pi) - math.pi
    assert world[:, 3].min() < 0  # the heading wraps inside the segment
    got = relative_poses(world, continuous_heading(world[:, 3]))
    np.testing.assert_allclose(got, local, atol=1e-12)


def test_forward_motion_becomes_plus_x_in_the_segment_frame():
    # A fish heading 90 deg (towards -z) glides 5 cm: in its segment it moves along +x.
    pattern = "PPPPPP"
    poses = poses_from_pattern(pattern, np.full(6, 90.0))
    poses[:, 2] = -np.linspace(0, 0.05, 6)
    poses[:, 0] = 0.3
    segment = segment_track(track_of(poses), "p.csv").segments[0]
    np.testing.assert_allclose(segment.poses[:, 0], np.linspace(0, 0.05, 6), atol=1e-12)
    np.testing.assert_allclose(segment.poses[:, [1, 2, 3]], 0.0, atol=1e-12)


def test_speeds_are_horizontal_central_differences():
    fps = 25.0
    t = np.arange(20) / fps
    # speed 0.05 + 0.2 t along a heading of 30 deg, plus vertical motion that must not count
    distance = 0.05 * t + 0.1 * t**2
    direction = math.radians(30.0)
    positions = np.stack(
        [distance * math.cos(direction), 0.1 + 0.3 * t, -distance * math.sin(direction)], axis=1
    )
    speed = horizontal_speed(positions, fps)
    # central differences are exact for a quadratic path; the ends are one-sided
    np.testing.assert_allclose(speed[1:-1], 0.05 + 0.2 * t[1:-1], rtol=1e-12)
    assert speed[0] == pytest.approx(0.05 + 0.1 / fps, rel=1e-12)

    poses = poses_from_pattern("PPPPPP VVVV PPPPPPPPPP")
    poses[:, :3] = positions
    library = segment_track(track_of(poses, fps=fps), "p.csv")
    assert library.fps == pytest.approx(fps, rel=1e-12)
    turn = library.segments[1]
    assert (turn.first_frame, turn.last_frame) == (5, 10)
    assert turn.v_begin == pytest.approx(0.05 + 0.2 * t[5], rel=1e-9)
    assert turn.v_end == pytest.approx(0.05 + 0.2 * t[10], rel=1e-9)


def test_speed_bins_are_equal_width_up_to_the_largest_boundary_speed():
    fps = 30.0
    poses = poses_from_pattern("PPPPPP VVVV PPPPPP VVVV PPPPPP")
    poses[:, 0] = np.cumsum(np.linspace(0.02, 0.2, len(poses))) / fps
    library = segment_track(track_of(poses, fps=fps), "p.csv", n_speed_bins=4)
    top = max(max(s.v_begin, s.v_end) for s in library.segments)
    np.testing.assert_allclose(library.speed_bins, np.linspace(0.0, top, 5), rtol=1e-12)
    bins = library.speed_bin(library.v_end)
    assert bins.max() == 3 and bins.min() >= 0


def test_speed_bins_of_a_still_fish_still_increase():
    edges = speed_bin_edges(np.zeros(6), 3)
    assert edges[0] == 0.0 and np.all(np.diff(edges) > 0)


# --------------------------------------------------------------------- fish, gaps, bad tracks


def test_each_fish_is_segmented_on_its_own():
    a = poses_from_pattern("PPPPP VV PPPPP")
    b = poses_from_pattern("VV PPPPPPPP")
    b[:, 1] = 0.3
    # rows interleaved as a multi-fish poses.csv would hold them: frame by frame
    order = []
    for f in range(max(len(a), len(b))):
        if f < len(a):
            order.append(("1", f, a[f]))
        if f < len(b):
            order.append(("0", f, b[f]))
    poses = np.array([row for _, _, row in order])
    frame = np.array([f for _, f, _ in order])
    fish = np.array([name for name, _, _ in order])
    track = PoseTrack(poses=poses, time_s=frame / 30.0, frame=frame, extra={"fish": fish})
    library = segment_track(track, "school.csv")
    got = [(s.fish, s.label, s.first_frame, s.last_frame) for s in library.segments]
    assert got == [
        ("1", "deceleration", 0, 4),
        ("1", "acceleration", 4, 7),
        ("1", "deceleration", 7, 11),
        ("0", "deceleration", 2, 9),
    ]
    assert library.fps == pytest.approx(30.0)


def test_no_segment_spans_a_gap_in_the_frame_numbers():
    poses = poses_from_pattern("PPPPPPPPPP")
    frame = np.array([0, 1, 2, 3, 4, 5, 20, 21, 22, 23])
    track = PoseTrack(poses=poses, time_s=frame / 30.0, frame=frame)
    library = segment_track(track, "p.csv")
    assert [(s.first_frame, s.last_frame) for s in library.segments] == [(0, 5), (20, 23)]


def test_frames_that_go_back_are_rejected():
    poses = poses_from_pattern("PPPPPP")
    frame = np.array([0, 1, 2, 2, 3, 4])
    track = PoseTrack(poses=poses, time_s=np.arange(6) / 30.0, frame=frame)
    with pytest.raises(AquariumError, match="p.csv: frame numbers must increase"):
        segment_track(track, "p.csv")


def test_track_without_segment_is_one_line():
    poses = poses_from_pattern("VVV PP VVV")  # P run too short, no P on both sides of a V run
    with pytest.raises(AquariumError) as info:
        segment_track(track_of(poses), "p.csv")
    assert "p.csv: no segment found" in str(info.value) and "\n" not in str(info.value)


def test_rules_reject_a_one_frame_glide():
    with pytest.raises(ValueError):
        SegmentationRules(min_glide_frames=1)


def test_every_segment_maps_back_onto_its_source_rows(rng):
    # Segments of a wandering track, placed back at their first source pose with the inverse
    # transform written out by hand, give the source rows again (shared boundaries included).
    pattern = "PPPPP VVV PP VVVV PPPPPP VVVVV PPPPP VV PPPP"
    n = len(pattern.replace(" ", ""))
    poses = poses_from_pattern(pattern, np.cumsum(rng.uniform(-8, 12, n)))
    poses[:, 0] = np.cumsum(rng.uniform(0, 0.004, n))
    poses[:, 1] = 0.2 + np.cumsum(rng.uniform(-0.001, 0.001, n))
    poses[:, 2] = np.cumsum(rng.uniform(-0.004, 0.004, n))
    poses[:, 4] = rng.uniform(-0.1, 0.1, n)
    source = poses.copy()
    source[:, 3] = (source[:, 3] + math.pi) % (2 * math.pi) - math.pi  # as a file would wrap it
    library = segment_track(track_of(source, first_frame=40), "p.csv")
    assert len(library.segments) >= 7
    for segment in library.segments:
        rows = np.arange(segment.first_frame, segment.last_frame + 1) - 40
        g0, ry0 = source[rows[0], :3], source[rows[0], 3]
        c, s = math.cos(ry0), math.sin(ry0)
        x, y, z = segment.poses[:, 0], segment.poses[:, 1], segment.poses[:, 2]
        world = np.stack([g0[0] + c * x + s * z, g0[1] + y, g0[2] - s * x + c * z], axis=1)
        np.testing.assert_allclose(world, source[rows, :3], atol=1e-12)
        heading = ry0 + segment.poses[:, 3]
        np.testing.assert_allclose(np.cos(heading), np.cos(source[rows, 3]), atol=1e-12)
        np.testing.assert_allclose(np.sin(heading), np.sin(source[rows, 3]), atol=1e-12)
        np.testing.assert_array_equal(segment.poses[:, 4:], source[rows, 4:])
        assert segment.poses[0, 3] == 0.0

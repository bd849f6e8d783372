"""Cutting a captured pose track into motion segments (paper 4.1).

The rules, each in its own function below:

1. A frame is a *basic posture* P when every bend ``|a0..a3|`` is at most the basic threshold
   (4 degrees by default; exactly 4 is still P).
2. A *deceleration* (a glide, paper Fig. 9 F0 -> F1) is a run of at least ``min_glide_frames``
   consecutive P frames, from its first to its last frame.
3. A *vibration* runs from the last P frame before a run of non-P frames to the first P frame
   after it. Non-P frames at the very start or end of a track (no P before or after them) belong
   to no vibration.
4. Two vibrations are *consecutive* when the P run between them (the frames from the end of one
   to the start of the other, both included) is shorter than ``min_glide_frames``: too short to
   be a deceleration.
5. Consecutive vibrations are merged greedily (paper 4.1.3): a run starts with one vibration and
   is extended with the next consecutive vibration while the heading change of the run, from its
   first frame to its last, stays below the merge threshold: the extended run must be below the
   threshold, and so must the run before the extension. The second condition only matters for a
   run of one vibration, and means that a vibration that is by itself a turn is never merged with
   the vibrations after it (a turn followed by a turn back stays two turns, it does not become an
   acceleration).
6. A vibration or merged run is an ``acceleration`` when its heading change ``|dry|`` is below
   the merge threshold, else a ``left_turn`` (``dry > 0``) or a ``right_turn``.

Heading changes are measured on the continuous heading (per-frame differences wrapped into
[-pi, pi) and summed), so a track whose ``ry`` wraps at +-180 degrees gives true changes.
Segments share their boundary frames. A short P run between two vibrations that are not merged
belongs to no segment: it is neither a glide nor part of a vibration.

Speeds are the horizontal (xz) speed of G from central differences at the track's frame rate.
Each segment's poses are expressed in the frame of its first pose (see
:class:`aquarium.motion.library.Segment`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import NamedTuple

import numpy as np

from aquarium.errors import AquariumError
from aquarium.motion.library import Segment, SegmentLibrary
from aquarium.pose import BENDS, GX, GZ, POSITION, RY, PoseTrack, rotation_y, wrap_angle

# Poses are read from files holding 1e-4 degree; a bend written as exactly the threshold must
# not fall out of P through the rounding of the degree -> radian conversion.
_THRESHOLD_SLACK_DEG = 1e-9
# A heading change must be below the merge threshold by more than float noise: a turn of exactly
# 15 degrees in a file is not merged, whatever the radian sums happen to round to.
_HEADING_SLACK_RAD = math.radians(1e-9)
# The file keeps speeds to 1e-6 m/s; narrower bins would collapse when written.
_MIN_BIN_WIDTH = 1e-5


@dataclass(frozen=True)
class SegmentationRules:
    """The thresholds of the rules above (defaults are the paper's and the product's)."""

    basic_threshold_deg: float = 4.0
    merge_threshold_deg: float = 15.0
    min_glide_frames: int = 4

    def __post_init__(self):
        if not self.basic_threshold_deg > 0 or not self.merge_threshold_deg > 0:
            raise ValueError("thresholds must be positive")
        if self.min_glide_frames < 2:
            raise ValueError("min_glide_frames must be at least 2 (a glide has two ends)")


class Span(NamedTuple):
    """A segment inside one contiguous piece of track: inclusive row indices and its label."""

    first: int
    last: int
    label: str


# --------------------------------------------------------------------------------------------
# the rules, on one contiguous piece of one fish's track


def basic_postures(poses: np.ndarray, threshold_deg: float) -> np.ndarray:
    """Rule 1. ``poses`` (N, 9) radians -> (N,) bool, True where every ``|a_i| <= threshold``."""
    limit = math.radians(threshold_deg + _THRESHOLD_SLACK_DEG)
    return np.all(np.abs(poses[:, BENDS]) <= limit, axis=1)


def true_runs(mask: np.ndarray) -> np.ndarray:
    """Runs of True in ``mask`` (N,) bool, as (K, 2) int64 rows ``(first, last)``, inclusive."""
    padded = np.concatenate([[0], mask.astype(np.int8), [0]])
    steps = np.diff(padded)
    starts = np.flatnonzero(steps == 1)
    stops = np.flatnonzero(steps == -1) - 1
    return np.stack([starts, stops], axis=1).astype(np.int64)


def glide_spans(is_basic: np.ndarray, min_glide_frames: int) -> np.ndarray:
    """Rule 2. (K, 2) inclusive ``(first, last)`` of the P runs of at least ``min_glide_frames``."""
    runs = true_runs(is_basic)
    return runs[runs[:, 1] - runs[:, 0] + 1 >= min_glide_frames]


def vibration_spans(is_basic: np.ndarray) -> np.ndarray:
    """Rule 3. (K, 2) inclusive spans from the P frame before each non-P run to the P after it.

    Non-P runs touching the first or last frame have no P on one side and are dropped.
    """
    runs = true_runs(~is_basic)
    inside = (runs[:, 0] > 0) & (runs[:, 1] < len(is_basic) - 1)
    return runs[inside] + np.array([-1, 1])


def consecutive_vibrations(vibrations: np.ndarray, min_glide_frames: int) -> np.ndarray:
    """Rule 4. (K,) bool: True where vibration k follows vibration k-1 with no glide between.

    The P run between them spans ``vibrations[k-1, 1] .. vibrations[k, 0]`` (both included).
    Element 0 is False.
    """
    between = vibrations[1:, 0] - vibrations[:-1, 1] + 1
    return np.concatenate([[False], between < min_glide_frames])


def continuous_heading(ry: np.ndarray) -> np.ndarray:
    """(N,) heading in radians without jumps: ``ry[0]`` plus the summed wrapped frame steps."""
    steps = wrap_angle(np.diff(ry))
    return ry[0] + np.concatenate([[0.0], np.cumsum(steps)])


def merge_vibrations(
    vibrations: np.ndarray, consecutive: np.ndarray, heading: np.ndarray, threshold_rad: float
) -> np.ndarray:
    """Rule 5. Greedy merge of consecutive vibrations, (K, 2) spans -> (M, 2) spans, M <= K.

    ``heading`` (N,) is the continuous heading in radians; see the module docstring for the
    reading of "merge" that this implements.
    """
    if len(vibrations) == 0:
        return vibrations

    def below(first: int, last: int) -> bool:
        return abs(heading[last] - heading[first]) < threshold_rad - _HEADING_SLACK_RAD

    merged = []
    first, last = vibrations[0]
    # This loop runs once per vibration (a few per second of video), not per frame.
    for k in range(1, len(vibrations)):
        start, stop = vibrations[k]
        if consecutive[k] and below(first, last) and below(first, stop):
            last = stop
        else:
            merged.append((first, last))
            first, last = start, stop
    merged.append((first, last))
    return np.array(merged, dtype=np.int64)


def turn_labels(spans: np.ndarray, heading: np.ndarray, threshold_rad: float) -> np.ndarray:
    """Rule 6. (M,) labels of vibration runs ``spans`` (M, 2) from the heading change over each."""
    change = heading[spans[:, 1]] - heading[spans[:, 0]] if len(spans) else np.zeros(0)
    turn = np.where(change > 0, "left_turn", "right_turn")
    return np.where(np.abs(change) < threshold_rad - _HEADING_SLACK_RAD, "acceleration", turn)


def split_piece(poses: np.ndarray, rules: SegmentationRules) -> list[Span]:
    """All segments of one contiguous track ``poses`` (N, 9) radians, ordered by first frame."""
    is_basic = basic_postures(poses, rules.basic_threshold_deg)
    heading = continuous_heading(poses[:, RY])
    threshold = math.radians(rules.merge_threshold_deg)
    glides = glide_spans(is_basic, rules.min_glide_frames)
    vibrations = vibration_spans(is_basic)
    consecutive = consecutive_vibrations(vibrations, rules.min_glide_frames)
    runs = merge_vibrations(vibrations, consecutive, heading, threshold)
    spans = [Span(int(a), int(b), "deceleration") for a, b in glides]
    labels = turn_labels(runs, heading, threshold)
    spans += [Span(int(a), int(b), str(label)) for (a, b), label in zip(runs, labels, strict=True)]
    return sorted(spans)


# --------------------------------------------------------------------------------------------
# what a segment carries


def horizontal_speed(positions: np.ndarray, fps: float) -> np.ndarray:
    """(N,) horizontal (xz) speed of G in m/s from ``positions`` (N, 3) m, central differences.

    The first and last frames use one-sided differences. N must be at least 2.
    """
    velocity = np.gradient(positions[:, [GX, GZ]], axis=0) * fps
    return np.hypot(velocity[:, 0], velocity[:, 1])


def relative_poses(poses: np.ndarray, heading: np.ndarray) -> np.ndarray:
    """``poses`` (n, 9) radians in the frame of their first pose, (n, 9) radians.

    G is moved to the origin and rotated by ``R_y(-ry0)`` so the first pose faces +x; ``ry``
    becomes ``heading - heading[0]`` (``heading`` (n,) is the continuous heading, radians);
    ``rz`` and the bends are kept.
    """
    return spans_relative_poses(poses, heading, np.array([[0, len(poses) - 1]]))[0]


def spans_relative_poses(
    poses: np.ndarray, heading: np.ndarray, spans: np.ndarray
) -> list[np.ndarray]:
    """The poses of every span, each in the frame of its own first pose, in one pass.

    ``poses`` (N, 9) radians and ``heading`` (N,) radians (continuous) of one piece of track;
    ``spans`` (K, 2) inclusive row ranges, which may share rows. Returns K arrays (n_k, 9),
    as :func:`relative_poses` of each span.
    """
    lengths = spans[:, 1] - spans[:, 0] + 1
    ends = np.cumsum(lengths)
    # rows: the row indices of all spans one after the other; first: each row's span start
    first = np.repeat(spans[:, 0], lengths)
    rows = first + np.arange(ends[-1]) - np.repeat(ends - lengths, lengths)
    out = poses[rows]  # fancy indexing: a new array
    offsets = out[:, POSITION] - poses[first][:, POSITION]
    out[:, POSITION] = np.einsum("mij,mj->mi", rotation_y(-heading[first]), offsets)
    out[:, RY] = heading[rows] - heading[first]
    return np.split(out, ends[:-1])


def speed_bin_edges(boundary_speeds: np.ndarray, n_bins: int) -> np.ndarray:
    """(n_bins + 1,) equal-width bin edges over [0, max of ``boundary_speeds``] (paper 4.2.1).

    ``boundary_speeds`` (K,) m/s are the begin and end speeds of the segments. Bins are at least
    ``_MIN_BIN_WIDTH`` wide so that a still fish still gets increasing edges.
    """
    top = float(np.max(boundary_speeds, initial=0.0))
    width = max(top / n_bins, _MIN_BIN_WIDTH)
    return np.arange(n_bins + 1) * width


# --------------------------------------------------------------------------------------------
# a whole poses.csv


def fish_rows(track: PoseTrack) -> list[tuple[str | None, np.ndarray]]:
    """Row indices of each fish, in order of first appearance; one ``(None, all rows)`` without
    a ``fish`` column."""
    if "fish" not in track.extra:
        return [(None, np.arange(len(track.poses)))]
    names = np.char.strip(track.extra["fish"].astype(str))
    _, first_rows, inverse = np.unique(names, return_index=True, return_inverse=True)
    order = np.argsort(first_rows)
    return [(str(names[first_rows[g]]), np.flatnonzero(inverse == g)) for g in order]


def contiguous_pieces(frame: np.ndarray) -> list[slice]:
    """Slices of ``frame`` (N,) int over which frame numbers step by exactly 1."""
    breaks = np.flatnonzero(np.diff(frame) != 1) + 1
    edges = np.concatenate([[0], breaks, [len(frame)]])
    return [slice(int(a), int(b)) for a, b in zip(edges[:-1], edges[1:], strict=True)]


def frame_rate(track: PoseTrack, source: str) -> float:
    """Frames per second from the least-squares slope of ``time_s`` over ``frame``.

    Using every row makes the rate exact to the file's time rounding (1e-6 s), where the
    median of single steps of a rounded column is off by parts in 1e5 (30.0003 for 30 fps).
    """
    frame = track.frame - track.frame.mean()
    time = track.time_s - track.time_s.mean()
    variance = float(frame @ frame)
    if variance == 0:
        raise AquariumError(f"{source}: fewer than two distinct frames: no frame rate")
    seconds_per_frame = float(frame @ time) / variance
    if seconds_per_frame <= 0:
        raise AquariumError(f"{source}: time_s does not grow with frame: no frame rate")
    return 1.0 / seconds_per_frame


def _check_frames_increase(frame: np.ndarray, source: str, fish: str | None) -> None:
    bad = np.flatnonzero(np.diff(frame) <= 0)
    if bad.size:
        who = f"fish {fish}: " if fish is not None else ""
        raise AquariumError(
            f"{source}: {who}frame numbers must increase, but frame {frame[bad[0] + 1]} follows "
            f"frame {frame[bad[0]]}"
        )


def segment_track(
    track: PoseTrack,
    source_file: str,
    rules: SegmentationRules | None = None,
    n_speed_bins: int = 3,
    body_length_m: float = 0.2,
) -> SegmentLibrary:
    """Cut ``track`` into a :class:`SegmentLibrary`.

    Each fish (``fish`` column) is segmented on its own, and a fish's track is split where frame
    numbers jump, so that no segment spans missing frames. Segment ids are 0.. in the order fish,
    then frame. ``source_file`` names the track in messages; its file name is stored as the
    segments' provenance. Raises :class:`AquariumError` when frames do not increase or no segment
    is found.
    """
    rules = rules or SegmentationRules()
    fps = frame_rate(track, source_file)
    name = Path(source_file).name
    segments: list[Segment] = []
    for fish, rows in fish_rows(track):
        frame = track.frame[rows]
        _check_frames_increase(frame, source_file, fish)
        for piece in contiguous_pieces(frame):
            poses = track.poses[rows[piece]]
            if len(poses) < 2:
                continue
            heading = continuous_heading(poses[:, RY])
            speed = horizontal_speed(poses[:, POSITION], fps)
            spans = split_piece(poses, rules)
            if not spans:
                continue
            bounds = np.array([(span.first, span.last) for span in spans])
            relative = spans_relative_poses(poses, heading, bounds)
            for span, span_poses in zip(spans, relative, strict=True):
                segments.append(
                    Segment(
                        id=len(segments),
                        label=span.label,
                        source_file=name,
                        first_frame=int(frame[piece][span.first]),
                        last_frame=int(frame[piece][span.last]),
                        v_begin=float(speed[span.first]),
                        v_end=float(speed[span.last]),
                        poses=span_poses,
                        fish=fish,
                    )
                )
    if not segments:
        n_basic = int(basic_postures(track.poses, rules.basic_threshold_deg).sum())
        raise AquariumError(
            f"{source_file}: no segment found ({len(track.poses)} frames, {n_basic} of them basic "
            f"postures at +-{rules.basic_threshold_deg:g} deg; a segment needs a glide of "
            f"{rules.min_glide_frames} basic frames or a vibration between two of them)"
        )
    boundary = np.array([[s.v_begin, s.v_end] for s in segments])
    return SegmentLibrary(
        fps=fps,
        body_length_m=float(body_length_m),
        speed_bins=speed_bin_edges(boundary, n_speed_bins),
        segments=segments,
    )

"""``aquarium segment POSES.csv --out LIBRARY.json``: cut a captured track into segments."""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np

from aquarium.body.shape_file import read_shape, shape_path_for
from aquarium.commands._args import positive_float, positive_int
from aquarium.errors import AquariumError
from aquarium.fileio import check_writable
from aquarium.motion.library import LABELS, SegmentLibrary, write_library
from aquarium.motion.segmentation import SegmentationRules, segment_track
from aquarium.pose import PoseTrack, read_poses

DEFAULT_BODY_LENGTH = 0.2  # metres, for a track without a shape file


def _glide_frames(text: str) -> int:
    value = positive_int(text)
    if value < 2:
        raise argparse.ArgumentTypeError(f"a glide needs at least 2 frames, got {value}")
    return value


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "segment",
        help="cut a poses.csv track into a library of motion segments",
        description=(
            "Split a captured pose track into deceleration, acceleration and turn segments "
            "(paper 4.1) and write them as a segment library (JSON). A track with a 'fish' "
            "column is segmented fish by fish."
        ),
    )
    parser.add_argument("poses", metavar="POSES.csv", help="the captured track (poses.csv)")
    parser.add_argument(
        "--out", metavar="LIBRARY.json", required=True, help="the segment library to write"
    )
    parser.add_argument(
        "--basic-threshold-deg",
        metavar="DEG",
        type=positive_float,
        default=4.0,
        help="a frame is a basic posture when every |a_i| is at most this (default 4)",
    )
    parser.add_argument(
        "--merge-threshold-deg",
        metavar="DEG",
        type=positive_float,
        default=15.0,
        help="vibrations merge while the heading changes less than this; above it a run is a "
        "turn (default 15)",
    )
    parser.add_argument(
        "--min-glide-frames",
        metavar="N",
        type=_glide_frames,
        default=4,
        help="basic frames in a row that make a deceleration segment (default 4)",
    )
    parser.add_argument(
        "--speed-bins",
        metavar="N",
        type=positive_int,
        default=3,
        help="number of equal-width speed bins for connecting segments (default 3)",
    )
    parser.add_argument(
        "--body-length",
        metavar="METRES",
        type=positive_float,
        default=None,
        help="body length of the captured fish in metres (default: the length in "
        "POSES.shape.json beside the poses, as aquarium extract writes it, else 0.2)",
    )
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    # Fail on an unwritable output before doing the work.
    check_writable(args.out)
    track = read_poses(args.poses)
    rules = SegmentationRules(
        basic_threshold_deg=args.basic_threshold_deg,
        merge_threshold_deg=args.merge_threshold_deg,
        min_glide_frames=args.min_glide_frames,
    )
    library = segment_with_shape(track, args.poses, rules, args.speed_bins, args.body_length)
    try:
        write_library(args.out, library)
    except OSError as err:
        raise AquariumError(f"{args.out}: cannot write ({err.strerror or err})") from None
    n_fish = len({s.fish for s in library.segments})
    print(f"{args.poses}: {len(track.poses)} frames at {library.fps:g} fps", end="")
    print(f", {n_fish} fish" if n_fish > 1 else "")
    print(summary(library))
    print(f"wrote {len(library.segments)} segments to {args.out}")
    return 0


def segment_with_shape(
    track: PoseTrack,
    poses_path: str,
    rules: SegmentationRules,
    n_speed_bins: int,
    body_length: float | None,
) -> SegmentLibrary:
    """Segment ``track`` (read from ``poses_path``); the body in ``POSES.shape.json`` beside
    it, if there is one, goes into the library and gives the body length unless
    ``body_length`` (metres) is set."""
    shape_path = Path(shape_path_for(poses_path))
    shape = read_shape(shape_path) if shape_path.is_file() else None
    if body_length is None:
        body_length = shape.length if shape is not None else DEFAULT_BODY_LENGTH
    library = segment_track(
        track,
        source_file=str(poses_path),
        rules=rules,
        n_speed_bins=n_speed_bins,
        body_length_m=body_length,
    )
    library.shape = shape
    return library


def summary(library: SegmentLibrary) -> str:
    """A small table: per label, the number of segments, their durations and speeds."""
    lines = [
        f"{'label':<13}{'count':>6}  {'frames min/mean/max':>20}  {'total s':>8}  "
        f"{'v_begin m/s':>13}  {'v_end m/s':>13}"
    ]
    for label in LABELS:
        chosen = [s for s in library.segments if s.label == label]
        if not chosen:
            lines.append(f"{label:<13}{0:>6}")
            continue
        frames = np.array([s.n_frames for s in chosen])
        # A segment of n frames lasts n - 1 frame intervals.
        seconds = (frames - 1).sum() / library.fps
        v_begin = np.array([s.v_begin for s in chosen])
        v_end = np.array([s.v_end for s in chosen])
        lines.append(
            f"{label:<13}{len(chosen):>6}  "
            f"{f'{frames.min()}/{frames.mean():.1f}/{frames.max()}':>20}  {seconds:>8.2f}  "
            f"{f'{v_begin.min():.3f}-{v_begin.max():.3f}':>13}  "
            f"{f'{v_end.min():.3f}-{v_end.max():.3f}':>13}"
        )
    edges = ", ".join(f"{v:.3f}" for v in library.speed_bins)
    lines.append(f"speed bins (m/s): {edges}")
    return "\n".join(lines)

"""``aquarium extract --top TOP.mp4 --side SIDE.mp4 --calib calib.json --out poses.csv``: fit
the fish model to two synchronised videos, one pose per frame (paper 3.3)."""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np
from tqdm import tqdm

from aquarium.body.shape_file import shape_path_for, write_shape
from aquarium.commands._args import add_video_pair, non_negative_int, positive_int
from aquarium.errors import AquariumError
from aquarium.fileio import check_writable
from aquarium.motion.library import write_library
from aquarium.motion.segmentation import SegmentationRules, segment_track
from aquarium.pose import PoseTrack, write_poses


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "extract",
        help="fit the fish model to a top and a side video: one pose per frame",
        description=(
            "Fit the 3D fish model to synchronised top and side videos of one fish (paper 3.3) "
            "and write its poses (poses.csv with a score column; the calibrated body beside "
            "it as POSES.shape.json). Frames where the fish is lost are left out."
        ),
    )
    add_video_pair(parser, "the side view (without it: horizontal parameters only)")
    parser.add_argument("--calib", metavar="calib.json", required=True, help="the calibration")
    parser.add_argument("--out", metavar="poses.csv", required=True, help="the poses to write")
    parser.add_argument(
        "--overlay", metavar="CHECK.mp4", help="also write both views with the fit drawn on them"
    )
    parser.add_argument(
        "--library", metavar="LIBRARY.json", help="also segment the poses into a library"
    )
    parser.add_argument("--start", metavar="F", type=non_negative_int, default=0,
                        help="first frame to fit (default 0)")
    parser.add_argument("--frames", metavar="N", type=positive_int, default=None,
                        help="number of frames to fit (default: to the end)")
    parser.add_argument("--method", choices=("fit", "grid"), default="fit",
                        help="fit: least squares on all parameters (default); grid: the "
                        "paper's coarse-to-fine search")
    parser.add_argument("--background-top", metavar="IMAGE",
                        help="the top view without the fish (default: a median of the video)")
    parser.add_argument("--background-side", metavar="IMAGE",
                        help="the side view without the fish (default: a median of the video)")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    # The extractor (OpenCV, scipy) is imported here so that the command line's parsers stay
    # quick.
    from aquarium.extract import extract_poses, read_calibration
    from aquarium.extract.video import VideoReader

    outputs = [args.out, shape_path_for(args.out), args.overlay, args.library]
    for path in outputs:
        if path is not None:
            check_writable(path)
    if args.background_side and not args.side:
        raise AquariumError("--background-side: there is no --side video")
    calibration = read_calibration(args.calib)
    top = Path(args.top)
    side = Path(args.side) if args.side else None
    total = max(VideoReader(top).n_frames - args.start, 0)
    if args.frames is not None:
        total = min(total, args.frames)
    # The bar is for a person at a terminal; a log or a test sees the summary line only.
    with tqdm(total=total, unit="frame", desc="extract", leave=False,
              disable=not sys.stderr.isatty()) as bar:
        def progress(done: int) -> None:
            bar.update(done - progress.done)
            progress.done = done

        progress.done = 0

        began = time.perf_counter()
        extraction = extract_poses(
            top, side, calibration, method=args.method, start=args.start, frames=args.frames,
            background_top=args.background_top, background_side=args.background_side,
            progress=progress,
        )
        seconds = time.perf_counter() - began
    for warning in extraction.warnings:
        print(f"aquarium extract: warning: {warning}", file=sys.stderr)
    if len(extraction.frames) == 0:
        raise AquariumError(f"{top}: the fish was lost in every frame; nothing written")
    library = None
    if args.library:
        # Segmented before anything is written: a track with no segment writes nothing.
        library = segment_extraction(extraction, top, side, str(args.out))
    scores = np.array([f"{s:.4f}" for s in extraction.scores])
    write_poses(args.out, extraction.poses, fps=extraction.fps, frame=extraction.frames,
                extra={"score": scores})
    write_shape(shape_path_for(args.out), extraction.shape)
    if library is not None:
        write_library(args.library, library)
    if args.overlay:
        write_overlay(args.overlay, top, side, calibration, extraction, args.start)
    print(summary(extraction, seconds))
    return 0


def segment_extraction(
    extraction, top: Path, side: Path | None, source: str,
    rules: SegmentationRules | None = None,
):
    """The segment library (paper 4.1) of an :class:`~aquarium.extract.Extraction`, carrying
    the filmed body and its provenance (the videos' names, the fitted frame range, the
    method); ``source`` names the track in the segments' provenance; ``rules`` default to
    the paper's. A track with no segment raises one-line :class:`AquariumError`
    (segment_track's)."""
    first, last = int(extraction.frames[0]), int(extraction.frames[-1])
    provenance = {"top": top.name, "first_frame": first, "last_frame": last,
                  "method": extraction.method}
    if side is not None:
        provenance["side"] = side.name
    track = PoseTrack(poses=extraction.poses, time_s=extraction.frames / extraction.fps,
                      frame=extraction.frames)
    library = segment_track(track, source, rules or SegmentationRules(),
                            body_length_m=extraction.shape.length)
    library.shape, library.provenance = extraction.shape, provenance
    return library


def summary(extraction, seconds: float) -> str:
    """The one summary line: frames fitted and lost, mean score, speed, corrections."""
    n_fit, n_lost = len(extraction.frames), len(extraction.lost)
    rate = (n_fit + n_lost) / seconds if seconds > 0 else float("inf")
    reasons = ", ".join(f"{n} {reason}" for reason, n in extraction.lost_reasons.items())
    line = (
        f"fitted {n_fit} frames, lost {n_lost}" + (f" ({reasons})" if reasons else "")
        + f", mean score {float(np.mean(extraction.scores)):.3f}, {rate:.1f} frames/s, "
        f"{extraction.reacquired} re-acquired, {extraction.flips_corrected} flips corrected, "
        f"body length {extraction.shape.length * 1000:.1f} mm"
    )
    if extraction.top_only:
        line += "; top view only: gy at mid-height, rz = 0"
    return line


def write_overlay(path, top, side, calibration, extraction, start: int) -> None:
    """Both views side by side with the fit drawn on them, frames ``start`` on."""
    from aquarium.extract.overlay import overlay_frames
    from aquarium.extract.video import VideoReader
    from aquarium.media import video_writer

    readers = [VideoReader(top)] + ([VideoReader(side)] if side is not None else [])
    views = [calibration.top] + ([calibration.side] if side is not None else [])
    end = int(max(extraction.frames.max(), extraction.lost.max(initial=0))) + 1
    streams = [r.frames(start, end - start) for r in readers]
    frames = ((start + i, list(images)) for i, images in enumerate(zip(*streams, strict=False)))
    fitted = {int(f): (p, s) for f, p, s in zip(extraction.frames, extraction.poses,
                                                  extraction.scores, strict=True)}
    size = (sum(v.size[0] for v in views), max(v.size[1] for v in views))
    with video_writer(path, size, readers[0].fps) as writer:
        for image in overlay_frames(frames, views, extraction.shape, fitted):
            writer.write(image)

"""``aquarium groundtruth``: render a two-view lab recording of a poses.csv with known truth.

Writes ``DIR/top.mp4`` (looking down), ``DIR/side.mp4`` (through the front glass),
``DIR/calib.json`` (issue 8's format) and ``DIR/truth.csv`` (the poses, ``frame`` the video
frame index from 0), all four or none. The fish is not the extractor's body model
(:mod:`aquarium.groundtruth.fish`). The same arguments give the same files.
"""

from __future__ import annotations

import argparse
import sys

from aquarium.commands import _args
from aquarium.commands._args import in_range, parse_option
from aquarium.errors import AquariumError

MAX_NOISE = 64.0  # grey levels: beyond this the fish drowns in noise
MAX_BLUR = 10.0  # pixels


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "groundtruth",
        help="render a two-view lab recording of a poses.csv with known truth",
        description=(
            "Render the fish of POSES.csv as a lab would film it: a top view and a side view "
            "(orthographic), a pale tank with static marks, a dark textured fish with fins, "
            "sensor noise, blur and H.264 compression. Writes top.mp4, side.mp4, calib.json "
            "and truth.csv into DIR. The same arguments give the same files."
        ),
    )
    parser.add_argument(
        "--poses",
        required=True,
        metavar="POSES.csv",
        help="the poses to film (e.g. from aquarium swim; a fish column for "
        "several fish); frames must be consecutive",
    )
    parser.add_argument(
        "--out",
        required=True,
        metavar="DIR",
        help="folder for the recording (created if its parent exists)",
    )
    parser.add_argument(
        "--size",
        default="640x480",
        metavar="WxH",
        help="image size of each view in pixels (default 640x480)",
    )
    parser.add_argument(
        "--seed",
        default="0",
        metavar="S",
        help="seeds the fish's markings, the tank's marks and the noise (default 0)",
    )
    parser.add_argument(
        "--frames", default=None, metavar="N", help="record only the first N frames (default all)"
    )
    parser.add_argument(
        "--noise",
        default="2",
        metavar="GREY",
        help="sensor noise, standard deviation in grey levels 0..255 (default 2; 0 for none)",
    )
    parser.add_argument(
        "--blur",
        default="0.7",
        metavar="PIXELS",
        help="optical blur, Gaussian sigma in pixels (default 0.7; 0 for none)",
    )
    parser.add_argument(
        "--body-length",
        default="0.2",
        metavar="METRES",
        help="the fish's body length, snout to tail base (default 0.2)",
    )
    parser.add_argument(
        "--tank",
        default="0.9x0.45x0.45",
        metavar="WxHxD",
        help="tank inside size in metres, x by y (up) by z (default 0.9x0.45x0.45)",
    )
    parser.set_defaults(func=run)


def _non_negative(option: str, text: str, high: float) -> float:
    try:
        value = float(text)
    except ValueError:
        raise AquariumError(f"{option}: expected a number, got {text!r}") from None
    return in_range(option, value, 0.0, high)


class _Progress:
    """A progress bar on stderr that appears with the first rendered frame, so a refusal
    before any work stays one line."""

    def __init__(self) -> None:
        self._bar = None

    def __call__(self, done: int, total: int) -> None:
        if self._bar is None:
            from tqdm import tqdm

            self._bar = tqdm(
                total=total, desc="groundtruth", unit="frame", file=sys.stderr, leave=False
            )
        self._bar.update(done - self._bar.n)

    def close(self) -> None:
        if self._bar is not None:
            self._bar.close()


def run(args: argparse.Namespace) -> int:
    from aquarium.groundtruth.fish import TruthFish
    from aquarium.groundtruth.recording import Camera, record_poses
    from aquarium.tank import Tank

    size = parse_option("--size", args.size, _args.size)
    seed = parse_option("--seed", args.seed, _args.non_negative_int)
    frames = (
        None if args.frames is None else parse_option("--frames", args.frames, _args.positive_int)
    )
    noise = _non_negative("--noise", args.noise, MAX_NOISE)
    blur = _non_negative("--blur", args.blur, MAX_BLUR)
    length = parse_option("--body-length", args.body_length, _args.positive_float)
    tank = Tank(*parse_option("--tank", args.tank, _args.tank))

    progress = _Progress()
    try:
        recording = record_poses(
            args.poses,
            args.out,
            tank=tank,
            fish=TruthFish(length=length),
            camera_model=Camera(size=size, noise=noise, blur=blur),
            seed=seed,
            frames=frames,
            progress=progress,
        )
    finally:
        progress.close()
    frames_done, fish = recording.poses.shape[:2]
    print(
        f"groundtruth: {frames_done} frames of {fish} fish at {recording.fps:g} fps, "
        f"{size[0]}x{size[1]} px, top {recording.top.pixels_per_metre:.1f} px/m, "
        f"side {recording.side.pixels_per_metre:.1f} px/m -> {args.out}"
    )
    return 0

"""``aquarium app`` (and plain ``aquarium``): the aquarium window.

Every argument and the library are checked before the window opens, so a mistake is one line
and exit 2 with nothing on screen; so is a machine with no display (``aquarium render`` draws
without one).
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path

from aquarium.commands._args import (
    add_scene,
    in_range,
    non_negative_int,
    parse_option,
    positive_float,
)
from aquarium.commands._args import scene as parse_scene
from aquarium.commands._args import size as parse_size
from aquarium.commands._notice import first_start_notice
from aquarium.errors import AquariumError
from aquarium.fileio import check_writable

CAMERAS = ("perspective", "top", "front")


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "app",
        help="open the aquarium window (the default command)",
        description=(
            "Open the aquarium: fish scheduled live from a segment library. Left-drag orbits, "
            "right-drag pans, the wheel zooms; click a fish to select it, then click in the "
            "water to give it control points. Space pauses, P takes a screenshot, V records."
        ),
    )
    add_arguments(parser)
    parser.set_defaults(func=run)


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--fish", default="10", metavar="N", help="number of fish (default 10)")
    parser.add_argument("--library", default=None, metavar="LIBRARY.json",
                        help="segment library to swim from (default: the packaged one)")
    parser.add_argument("--size", default="1280x720", metavar="WxH",
                        help="window size (default 1280x720)")
    parser.add_argument("--camera", default="perspective", metavar="|".join(CAMERAS),
                        help="the starting view (default perspective; keys 1, 2, 3 switch)")
    parser.add_argument("--seed", default="0", metavar="S",
                        help="seeds the scheduler and the fish's looks (default 0)")
    parser.add_argument("--fish-length", default=None, metavar="METRES",
                        help="body length of the fish (default: the library's)")
    parser.add_argument("--screenshot-dir", default=".", metavar="DIR",
                        help="where P and V write screenshots and videos (default: here)")
    parser.add_argument("--record-poses", default=None, metavar="POSES.csv",
                        help="write every fish's pose at every simulated frame here on exit")
    parser.add_argument("--frames", default=None, metavar="N",
                        help="draw N frames, then exit (for tests and benchmarks)")
    add_scene(parser)


def options_from(args: argparse.Namespace):
    """The checked :class:`~aquarium.app.aquarium_app.AppOptions` of ``args``."""
    with first_start_notice():
        from aquarium.app.aquarium_app import AppOptions
    from aquarium.motion.library import read_library
    from aquarium.motion.synthetic_library import DEFAULT_LIBRARY_ASSET, read_default_library

    fish = int(in_range("--fish", parse_option("--fish", args.fish, non_negative_int), 0, 4096))
    size = parse_option("--size", args.size, parse_size)
    if size[0] < 320 or size[1] < 240:
        raise AquariumError(f"--size: the window needs at least 320x240, got {args.size}")
    if args.camera not in CAMERAS:
        raise AquariumError(f"--camera: expected one of {', '.join(CAMERAS)}, got {args.camera!r}")
    features = parse_option("--scene", args.scene, parse_scene)
    seed = int(in_range("--seed", parse_option("--seed", args.seed, non_negative_int), 0,
                        2**63 - 1))
    fish_length = None
    if args.fish_length is not None:
        fish_length = parse_option("--fish-length", args.fish_length, positive_float)
        in_range("--fish-length", fish_length, 0.01, 0.4)
    frames = None
    if args.frames is not None:
        frames = int(parse_option("--frames", args.frames, non_negative_int))
        in_range("--frames", frames, 1, 10_000_000)
    shots = Path(args.screenshot_dir).resolve()  # printed paths then say where files went
    if not shots.is_dir():
        raise AquariumError(f"--screenshot-dir {shots}: no such folder")
    if not os.access(shots, os.W_OK):
        raise AquariumError(f"--screenshot-dir {shots}: not writable")
    record = check_writable(args.record_poses) if args.record_poses is not None else None
    if args.library is not None:
        library, library_path = read_library(args.library), str(args.library)
    else:
        library, library_path = read_default_library(), f"(packaged) {DEFAULT_LIBRARY_ASSET}"
    return AppOptions(library=library, library_path=library_path, fish=fish, size=size,
                      camera=args.camera, seed=seed, fish_length=fish_length,
                      screenshot_dir=shots, record_poses=record, frames=frames,
                      features=features)


def run(args: argparse.Namespace) -> int:
    options = options_from(args)
    from aquarium.app.aquarium_app import AquariumApp

    return AquariumApp(options).run()

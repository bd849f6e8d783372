"""``aquarium synth``: chain library segments into pose tracks for K fish (paper 4.2, 5).

Without ``--library`` the packaged default library is used (``assets/
default-library.json``, segmented from the procedural swimmer until a library extracted from
video exists; see tools/build_default_library.py).
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

from aquarium.commands import _args
from aquarium.commands._notice import first_start_notice
from aquarium.errors import AquariumError
from aquarium.fileio import check_writable
from aquarium.motion.library import read_library
from aquarium.motion.planners import PLANNERS
from aquarium.motion.synthetic_library import DEFAULT_LIBRARY_ASSET, read_default_library
from aquarium.pose import write_poses
from aquarium.tank import Tank


def _point(text: str, where: str) -> np.ndarray:
    parts = text.split(",")
    try:
        values = np.array([float(p) for p in parts])
    except ValueError:
        raise AquariumError(f"{where}: expected x,y,z in metres, got {text!r}") from None
    if len(values) != 3 or not np.all(np.isfinite(values)):
        raise AquariumError(f"{where}: expected three finite numbers x,y,z, got {text!r}")
    return values


def parse_points(text: str) -> np.ndarray:
    """``"x,y,z;x,y,z"`` -> (m, 3) metres; one clear line on any defect."""
    items = [item.strip() for item in text.split(";") if item.strip()]
    if not items:
        raise AquariumError("--control-points: no point given (expected x,y,z;x,y,z;...)")
    return np.stack([_point(item, f"--control-points point {i}") for i, item in enumerate(items)])


def register(subparsers) -> None:
    parser = subparsers.add_parser("synth", help="synthesise fish motion from a segment library")
    parser.add_argument(
        "--library", default=None,
        help=f"library.json (default: the packaged {DEFAULT_LIBRARY_ASSET})",
    )
    parser.add_argument("--frames", required=True, type=_args.positive_int, metavar="N")
    parser.add_argument("--seed", type=_args.non_negative_int, default=0, metavar="S",
                        help="seeds the random walk and the start positions (default 0)")
    parser.add_argument("--out", required=True, help="output poses.csv")
    parser.add_argument("--fish", type=_args.positive_int, default=1)
    parser.add_argument("--tank", type=_args.tank, default=(0.9, 0.45, 0.45), help="WxHxD m")
    parser.add_argument("--body-length", type=_args.positive_float, default=None, help="m")
    parser.add_argument("--control-points", default=None, help='"x,y,z;x,y,z;..." metres')
    parser.add_argument("--arrive-radius", type=_args.positive_float, default=0.05, help="m")
    parser.add_argument("--planner", choices=PLANNERS, default="lookahead")
    parser.add_argument("--start", default=None, help="x,y,z metres (all fish)")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    check_writable(args.out)
    with first_start_notice():
        from aquarium.motion.scheduler import Scheduler
    library = read_library(args.library) if args.library is not None else read_default_library()
    tank = Tank(*args.tank)
    points = parse_points(args.control_points) if args.control_points is not None else None
    start = _point(args.start, "--start") if args.start is not None else None
    if start is not None and not tank.contains(start):
        raise AquariumError(f"--start {args.start}: outside the tank")
    if points is not None:
        outside = ~tank.contains(points)
        if outside.any():
            i = int(np.flatnonzero(outside)[0])
            raise AquariumError(f"--control-points point {i} ({args.control_points.split(';')[i]}) "
                                "is outside the tank")
    scheduler = Scheduler(
        library, args.fish, tank=tank, body_length=args.body_length, seed=args.seed, start=start
    )
    if points is not None:
        scheduler.set_control_points(points, args.arrive_radius, args.planner)
    k, n = args.fish, args.frames
    poses = np.empty((n, k, 9))
    ids = np.empty((n, k), dtype=np.int64)
    labels = np.empty((n, k), dtype=object)
    targets = np.empty((n, k), dtype=np.int64)
    for f in range(n):
        if f:
            scheduler.advance()
        poses[f], ids[f], labels[f], targets[f] = (
            scheduler.poses, scheduler.segment_ids, scheduler.labels, scheduler.target
        )
    extra = {
        "fish": np.tile(np.arange(k), n),
        "segment_id": ids.reshape(-1),
        "label": labels.reshape(-1),
    }
    if points is not None:
        extra["target"] = targets.reshape(-1)
    write_poses(
        args.out, poses.reshape(-1, 9), fps=library.fps,
        frame=np.repeat(np.arange(n), k), extra=extra,
    )
    reached = int(np.sum(np.where(scheduler.target < 0, len(points), scheduler.target))) \
        if points is not None else 0
    summary = f"synth: {n} frames, {k} fish"
    if points is not None:
        summary += f", {reached} of {len(points) * k} control-point visits reached"
    removed = scheduler.graph.removal_summary()
    if removed:
        summary += f"; graph removed {removed}"
    print(summary, file=sys.stderr)
    return 0

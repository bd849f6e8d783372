"""``aquarium swim``: write a procedurally swum pose sequence as ``poses.csv``.

The fish swim with :class:`aquarium.swimmer.swimmer.Swimmer` (carp beat-and-glide). One fish
gives one row per frame; several add a ``fish`` column, rows ordered by frame then fish. The
same arguments give the same file.
"""

from __future__ import annotations

import argparse

import numpy as np

from aquarium.commands import _args
from aquarium.commands._args import in_range, parse_option
from aquarium.errors import AquariumError
from aquarium.fileio import check_writable

MAX_FRAMES = 1_000_000
MAX_FISH = 4096
FPS_RANGE = (10.0, 240.0)  # below 10 fps the fastest tail beats alias (see Swimmer)


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "swim",
        help="write a procedurally swum pose sequence as poses.csv",
        description=(
            "Swim K fish procedurally (carp beat-and-glide: bursts of tail beats, glides with a "
            "straight body, turns, depth changes, staying clear of the glass) and write their "
            "poses as poses.csv. The same arguments give the same file."
        ),
    )
    parser.add_argument("--frames", default="300", metavar="N", help="frames (default 300)")
    parser.add_argument("--fps", default="30", metavar="FPS", help="frame rate (default 30)")
    parser.add_argument("--seed", default="0", metavar="S", help="random seed (default 0)")
    parser.add_argument(
        "--body-length",
        default="0.2",
        metavar="METRES",
        help="body length, snout to tail tip; several fish vary by up to 10%% (default 0.2)",
    )
    parser.add_argument(
        "--tank",
        default="0.9x0.45x0.45",
        metavar="WxHxD",
        help="tank inside size in metres, x by y (up) by z (default 0.9x0.45x0.45)",
    )
    parser.add_argument("--fish", default="1", metavar="K", help="number of fish (default 1)")
    parser.add_argument("--out", required=True, metavar="PATH", help="the poses.csv to write")
    parser.set_defaults(func=run)




def run(args: argparse.Namespace) -> int:
    from aquarium.pose import write_poses
    from aquarium.swimmer.swimmer import Swimmer
    from aquarium.tank import Tank

    out = check_writable(args.out)
    frames = parse_option("--frames", args.frames, _args.positive_int)
    frames = int(in_range("--frames", frames, 1, MAX_FRAMES))
    fps = in_range("--fps", parse_option("--fps", args.fps, _args.positive_float), *FPS_RANGE)
    seed = parse_option("--seed", args.seed, _args.non_negative_int)
    length = parse_option("--body-length", args.body_length, _args.positive_float)
    tank = Tank(*parse_option("--tank", args.tank, _args.tank))
    fish = parse_option("--fish", args.fish, _args.positive_int)
    fish = int(in_range("--fish", fish, 1, MAX_FISH))
    try:
        swimmer = Swimmer(fish, tank=tank, body_length=length, fps=fps, seed=seed)
    except AquariumError as err:
        raise AquariumError(f"--tank/--body-length: {err}") from None

    poses = swimmer.run(frames)  # (frames, K, 9)
    frame = np.repeat(np.arange(frames), fish)
    extra = {"fish": np.tile(np.arange(fish), frames)} if fish > 1 else None
    write_poses(out, poses.reshape(-1, 9), fps=fps, frame=frame, extra=extra)
    return 0

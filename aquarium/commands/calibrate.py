"""``aquarium calibrate --top TOP.mp4 --side SIDE.mp4 --top-rect X0,Y0,X1,Y1
--side-rect X0,Y0,X1,Y1 --tank W,H,D --out calib.json``: the two views' pixel mappings from the
tank's inner rectangle in each and its size in metres."""

from __future__ import annotations

import argparse

from aquarium.commands._args import add_video_pair
from aquarium.errors import AquariumError
from aquarium.fileio import check_writable
from aquarium.tank import Tank


def numbers(count: int, what: str):
    """An argparse type: ``count`` comma-separated numbers."""

    def parse(text: str) -> tuple[float, ...]:
        try:
            values = tuple(float(part) for part in text.split(","))
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected {what}, got {text!r}") from None
        if len(values) != count:
            raise argparse.ArgumentTypeError(f"expected {what}, got {text!r}")
        return values

    return parse


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "calibrate",
        help="make calib.json from the tank's rectangle in each view",
        description=(
            "Write calib.json: each view's orthographic mapping from the tank's inner "
            "rectangle in it (pixels read off a frame; top: its x by z extent, side: its x by "
            "y extent, water surface to floor) and the tank's size in metres."
        ),
    )
    add_video_pair(parser, "the side view")
    rect = numbers(4, "X0,Y0,X1,Y1 in pixels")
    parser.add_argument("--top-rect", metavar="X0,Y0,X1,Y1", type=rect, required=True)
    parser.add_argument("--side-rect", metavar="X0,Y0,X1,Y1", type=rect)
    parser.add_argument("--side-mirror", action="store_true",
                        help="the side view is seen through a mirror (columns grow with -x)")
    parser.add_argument("--tank", metavar="W,H,D", type=numbers(3, "W,H,D in metres"),
                        required=True, help="the tank's inner width, height and depth (m)")
    parser.add_argument("--out", metavar="calib.json", required=True)
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    # The extractor's package (OpenCV, scipy) is imported here so that the command line's
    # parsers stay quick.
    from aquarium.extract.calibration import Calibration, view_from_rectangle, write_calibration
    from aquarium.extract.video import VideoReader

    check_writable(args.out)
    if (args.side is None) != (args.side_rect is None):
        raise AquariumError("--side and --side-rect: give both or neither")
    if not all(v > 0 for v in args.tank):
        raise AquariumError(f"--tank: every size must be positive, got {args.tank}")
    tank = Tank(*args.tank)
    top = view_from_rectangle("top", VideoReader(args.top).size, args.top_rect, tank)
    side = None
    if args.side is not None:
        side = view_from_rectangle(
            "side", VideoReader(args.side).size, args.side_rect, tank, mirror=args.side_mirror
        )
    write_calibration(args.out, Calibration(tank, top, side))
    scales = f"top {top.pixels_per_metre:.1f}" + (
        f", side {side.pixels_per_metre:.1f}" if side else ""
    )
    print(f"wrote {args.out}: {scales} pixels per metre")
    return 0

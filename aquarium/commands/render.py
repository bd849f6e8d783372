"""``aquarium render``: draw the tank with N swimming fish to a PNG or an MP4.

The fish are scheduled from a segment library (the packaged default library, or
``--library``: :class:`aquarium.motion.source.ScheduledMotion`, the paper's method);
``--swimmer`` swims them procedurally instead, and ``--poses`` replays a poses.csv. All
randomness comes from ``--seed``, and llvmpipe is deterministic, so the same arguments give the
same bytes.
"""

from __future__ import annotations

import argparse
import sys

from aquarium.commands import _args
from aquarium.commands._args import in_range, parse_option
from aquarium.commands._notice import first_start_notice
from aquarium.errors import AquariumError
from aquarium.fileio import check_writable

CAMERAS = ("perspective", "top", "front")
PNG_SUFFIXES = (".png",)
VIDEO_SUFFIXES = (".mp4", ".m4v", ".mov")
MSAA_SAMPLES = 4  # smooth edges for files; the renderer's speed matters less here


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "render",
        help="draw the tank with N swimming fish to a PNG or MP4",
        description=(
            "Render the tank with N fish scheduled from a segment library (the packaged one by "
            "default), or swimming procedurally (--swimmer). A .png output takes one frame; "
            "a .mp4 output takes --frames frames (H.264 where available, else MPEG-4). The same "
            "arguments give the same file, byte for byte."
        ),
    )
    parser.add_argument("--fish", default="10", metavar="N", help="number of fish, 0 for none "
                        "(default 10)")
    parser.add_argument("--frames", default=None, metavar="F", help="frames to render (default 1,"
                        " or every frame of --poses; more than 1 needs a video output)")
    parser.add_argument("--poses", default=None, metavar="POSES.csv",
                        help="draw the motion in this poses.csv (e.g. from aquarium synth or "
                        "aquarium swim; a fish column for several fish) instead of scheduling "
                        "it; --fish is then taken from the file")
    parser.add_argument("--library", default=None, metavar="LIBRARY.json",
                        help="schedule the fish from this segment library (default: the "
                        "packaged one)")
    parser.add_argument("--swimmer", action="store_true",
                        help="swim the fish procedurally (the test motion generator) instead of "
                        "scheduling them from a library")
    parser.add_argument("--size", default="1280x720", metavar="WxH",
                        help="image size in pixels (default 1280x720)")
    parser.add_argument("--camera", default="perspective", metavar="|".join(CAMERAS),
                        help="perspective (whole tank, from the front and above), top (looking "
                        "down) or front (through the front glass); default perspective")
    parser.add_argument("--seed", default="0", metavar="S", help="seeds the swimming, the fish's"
                        " looks and the gravel (default 0)")
    parser.add_argument("--fish-length", default="0.2", metavar="METRES",
                        help="body length of the fish, snout to tail base (default 0.2)")
    parser.add_argument("--fps", default=None, metavar="FPS",
                        help="frame rate of the procedural swimming and of its video (--swimmer "
                        "only, default 30; scheduled fish move at their library's rate)")
    parser.add_argument("--out", required=True, metavar="PATH",
                        help="output file: .png (one frame) or .mp4")
    _args.add_scene(parser)
    parser.set_defaults(func=run)



def _integer(option: str, text: str, low: int, high: int) -> int:
    return int(in_range(option, parse_option(option, text, _args.non_negative_int), low, high))


def _options(args: argparse.Namespace) -> dict:
    """Validate every argument before any work; each problem is one line naming its option."""
    out = check_writable(args.out)
    suffix = out.suffix.lower()
    if suffix not in PNG_SUFFIXES + VIDEO_SUFFIXES:
        raise AquariumError(
            f"--out {args.out}: unknown file type {out.suffix or '(none)'!r}; use .png for a "
            f"picture or .mp4 for a video"
        )
    options = {
        "fish": _integer("--fish", args.fish, 0, 4096),
        "frames": 1 if args.frames is None else _integer("--frames", args.frames, 1, 100_000),
        "size": parse_option("--size", args.size, _args.size),
        "seed": _integer("--seed", args.seed, 0, 2**63 - 1),
        "fish_length": parse_option("--fish-length", args.fish_length, _args.positive_float),
        "fps": 30.0 if args.fps is None else parse_option("--fps", args.fps,
                                                          _args.positive_float),
        "video": suffix in VIDEO_SUFFIXES,
        "out": out,
        "features": parse_option("--scene", args.scene, _args.scene),
    }
    sources = [name for name, given in (("--poses", args.poses is not None),
                                        ("--swimmer", args.swimmer),
                                        ("--library", args.library is not None)) if given]
    if len(sources) > 1:
        raise AquariumError(f"{' and '.join(sources)}: choose one source of motion")
    if args.fps is not None and not args.swimmer:
        raise AquariumError("--fps: only for --swimmer (scheduled and recorded fish move at "
                            "their own frame rate)")
    if args.poses is not None:
        with first_start_notice():
            from aquarium.motion.source import RecordedMotion

        options["motion"] = RecordedMotion.read(args.poses, options["fish_length"])
        if args.frames is None and options["video"]:
            options["frames"] = options["motion"].n_frames
    if args.camera not in CAMERAS:
        raise AquariumError(f"--camera: expected one of {', '.join(CAMERAS)}, got {args.camera!r}")
    options["camera"] = args.camera
    if not options["video"] and options["frames"] > 1:
        raise AquariumError(
            f"--frames {options['frames']}: a .png holds one frame; write a .mp4 for more"
        )
    if not 0.01 <= options["fish_length"] <= 0.4:
        raise AquariumError(
            f"--fish-length: {options['fish_length']} m does not fit the tank; use 0.01 to 0.4"
        )
    if not options["fps"] <= 240:
        raise AquariumError(f"--fps: at most 240, got {options['fps']}")
    if "motion" not in options:
        options["motion"] = _motion(args, options)
    for name in ("fish", "fish_length", "fps"):
        del options[name]
    return options


def _motion(args: argparse.Namespace, options: dict):
    """The fish's motion source (None for an empty tank), built before any GL work."""
    if not options["fish"]:
        return None
    with first_start_notice():
        from aquarium.motion.source import ScheduledMotion, SwimmerMotion

    if args.swimmer:
        from aquarium.swimmer.swimmer import Swimmer

        return SwimmerMotion(Swimmer(options["fish"], body_length=options["fish_length"],
                                     fps=options["fps"], seed=options["seed"]))
    from aquarium.motion.library import read_library
    from aquarium.motion.scheduler import Scheduler
    from aquarium.motion.synthetic_library import read_default_library
    from aquarium.render.scenery.layout import scene_keep_out
    from aquarium.tank import DEFAULT_TANK

    library = read_library(args.library) if args.library is not None else read_default_library()
    return ScheduledMotion(Scheduler(library, options["fish"], body_length=options["fish_length"],
                                     seed=options["seed"],
                                     keep_out=scene_keep_out(options["features"], DEFAULT_TANK,
                                                             options["seed"])))


def run(args: argparse.Namespace) -> int:
    options = _options(args)
    # GL and the motion are imported here so that `aquarium --help` stays quick.
    from aquarium.render.render_file import render_to_file

    render_to_file(**options, progress=sys.stderr if options["frames"] > 1 else None)
    return 0

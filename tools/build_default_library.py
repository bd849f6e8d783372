"""Build ``assets/default-library.json``, the library ``aquarium synth`` uses by default.

A stand-in source of motion until a library extracted from video exists. One fish swims a
seeded track with the procedural swimmer (:class:`aquarium.swimmer.swimmer.Swimmer`, carp
beat-and-glide in the default tank), and the segmentation of paper 4.1
(:func:`aquarium.motion.segmentation.segment_track`) cuts it into glides, accelerations and
turns exactly as it would cut a captured track
(:func:`aquarium.motion.synthetic_library.swum_library`). So the asset is real segmented motion,
not hand-written segments; it is replaced by the output of ``aquarium segment`` on extracted
poses once such a library exists.

Before writing, the library is checked the way the app uses it: a scheduler for many fish in
the default tank must start and keep every fish inside without a last-resort fallback, and the
file must stay under ``MAX_BYTES``. Nothing is written when a check fails.

Usage: ``python tools/build_default_library.py [--frames N] [--seed S] [--out PATH]``
(the defaults rebuild the committed asset).
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

import numpy as np

from aquarium.errors import AquariumError
from aquarium.motion.graph import build_graph
from aquarium.motion.library import write_library
from aquarium.motion.scheduler import Scheduler
from aquarium.motion.synthetic_library import DEFAULT_LIBRARY_ASSET, swum_library

ASSET = Path(__file__).resolve().parents[1] / "assets" / DEFAULT_LIBRARY_ASSET
FRAMES = 6000  # 200 s at 30 fps: every kind of segment many times, about 0.6 MB
SEED = 1
BODY_LENGTH_M = 0.2  # the swimmer's and `aquarium segment`'s default fish
MAX_BYTES = 1_000_000
CHECK_FISH, CHECK_FRAMES = 200, 900


def check(library) -> str:
    """Schedule ``CHECK_FISH`` fish in the default tank; one line of figures, or raise."""
    graph = build_graph(library)
    scheduler = Scheduler(graph, CHECK_FISH, seed=0)
    inside = True
    for _ in range(CHECK_FRAMES):
        g = scheduler.advance()[:, :3]
        inside &= bool(np.all(scheduler.tank.contains(g)))
    if not inside or scheduler.fallbacks:
        raise AquariumError(
            f"check failed: inside={inside}, fallbacks={scheduler.fallbacks} "
            f"({CHECK_FISH} fish, {CHECK_FRAMES} frames)"
        )
    cycles = ", ".join("+".join(str(c) for c in cycle) for cycle in scheduler.orbits.cycles)
    removed = graph.removal_summary() or "nothing"
    return (f"{len(graph.core)} of {len(library.segments)} segments in the core (removed "
            f"{removed}); recovery cycles (core positions) {cycles}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=FRAMES)
    parser.add_argument("--seed", type=int, default=SEED)
    parser.add_argument("--out", type=Path, default=ASSET)
    args = parser.parse_args(argv)
    try:
        library = swum_library(n_frames=args.frames, seed=args.seed, body_length_m=BODY_LENGTH_M)
        figures = check(library)
        # Written beside the output first, so that a library over the size limit leaves the
        # existing asset as it was.
        draft = args.out.with_name(args.out.name + ".draft")
        write_library(draft, library)
        size = draft.stat().st_size
        if size > MAX_BYTES:
            draft.unlink()
            raise AquariumError(f"{args.out}: {size} bytes is over {MAX_BYTES}; use fewer frames")
        os.replace(draft, args.out)
    except AquariumError as err:
        print(f"build_default_library: error: {err}", file=sys.stderr)
        return 2
    labels = {}
    for segment in library.segments:
        labels[segment.label] = labels.get(segment.label, 0) + 1
    print(f"{args.out}: {len(library.segments)} segments {labels}, {size} bytes, from "
          f"{args.frames} frames of the swimmer (seed {args.seed})")
    print(figures)
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Build ``assets/zebrafish-library.json``: the segment library of the real larval zebrafish pair.

The pair is ``../shared/data/zebrapheno3d/`` (well_G2 = top view, well_G1 = side view, 300
frames at 30 fps; from haitao-chen0248/ZebraPheno3D, MIT licence, see its README and LICENSE).
``aquarium extract``'s method fits every frame (``tests/data/zebrapheno3d-calib.json`` holds
the README's measurements of the well), the poses are segmented as ``aquarium extract
--library`` segments them, and the library carries the filmed body, the provenance (videos,
source repository and commit, frame range) and the source's licence notice, which the MIT
licence asks every copy of a substantial portion to keep.

The larva is segmented by the paper's rules with two thresholds of its own
(:data:`LARVA_RULES`): the paper's 4° basic posture is an adult fish's straight body, and the
fitted larva at rest (G under half a body length a second) reads with a largest bend of 10°
at the median and 14° at the upper quartile (its big head and faint tail fit the model less
well than an adult's body), so under 4° it has almost no basic postures, hence no glides,
and its vibrations run together; 12° counts about 60 % of its resting frames as straight.
A glide of 3 frames (100 ms at 30 fps) is a larva's: its bouts last 3 to 6 frames, and the
frames lost against the walls cut its track into runs of a few frames.

The library is written whatever the segments are (it is the honest record of this clip), and
the tool says whether the scheduler can swim on it: a library whose segments form no
repeatable chain (each end's speed bin and pitch another's beginning) is refused by
``aquarium synth`` and the app, so it cannot replace the default library.

Usage: ``python tools/build_real_library.py [--data DIR] [--calib CALIB] [--out PATH]``
(the defaults rebuild the committed asset).
"""

from __future__ import annotations

import argparse
import sys
from collections import Counter
from pathlib import Path

from aquarium.commands.extract import segment_extraction
from aquarium.errors import AquariumError
from aquarium.extract import extract_poses, read_calibration
from aquarium.motion.graph import build_graph
from aquarium.motion.library import SegmentLibrary, write_library
from aquarium.motion.segmentation import SegmentationRules

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT.parent / "shared" / "data" / "zebrapheno3d"
CALIB = ROOT / "tests" / "data" / "zebrapheno3d-calib.json"
ASSET = ROOT / "assets" / "zebrafish-library.json"
TOP, SIDE = "well_G2_downsample.mp4", "well_G1_downsample.mp4"
LARVA_RULES = SegmentationRules(basic_threshold_deg=12.0, min_glide_frames=3)
SOURCE = ("haitao-chen0248/ZebraPheno3D, commit 8f1294b6d4611e9e4e4a70041bd1d4ab41336134, "
          "dataset/track/video/")


def build(data: Path, calib: Path) -> tuple[SegmentLibrary, str]:
    """The library of the pair in ``data`` and one line of what the extraction found."""
    licence = data / "LICENSE"
    if not licence.is_file():
        raise AquariumError(f"{licence}: no such file (the source's licence must travel along)")
    extraction = extract_poses(data / TOP, data / SIDE, read_calibration(calib))
    library = segment_extraction(extraction, data / TOP, data / SIDE, TOP, LARVA_RULES)
    library.provenance.update(
        source=SOURCE, licence=licence.read_text().strip(),
        basic_threshold_deg=LARVA_RULES.basic_threshold_deg,
        min_glide_frames=LARVA_RULES.min_glide_frames,
    )
    reasons = ", ".join(f"{n} {why}" for why, n in extraction.lost_reasons.items())
    found = (f"fitted {len(extraction.frames)} of {len(extraction.frames) + len(extraction.lost)}"
             f" frames (lost: {reasons or 'none'}), body length "
             f"{extraction.shape.length * 1000:.2f} mm")
    return library, found


def swimmable(library: SegmentLibrary) -> str:
    """Whether the scheduler can swim on ``library``: its core, or why not."""
    try:
        graph = build_graph(library)
    except AquariumError as err:
        return f"not swimmable: {err}"
    return f"swimmable: {len(graph.core)} of {len(library.segments)} segments in the core"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--data", type=Path, default=DATA, help="the zebrapheno3d folder")
    parser.add_argument("--calib", type=Path, default=CALIB, help="its calib.json")
    parser.add_argument("--out", type=Path, default=ASSET)
    args = parser.parse_args(argv)
    try:
        library, found = build(args.data, args.calib)
        write_library(args.out, library)
    except AquariumError as err:
        print(f"build_real_library: error: {err}", file=sys.stderr)
        return 2
    labels = Counter(segment.label for segment in library.segments)
    print(f"{args.out}: {len(library.segments)} segments {dict(sorted(labels.items()))}; {found}")
    print(swimmable(library))
    return 0


if __name__ == "__main__":
    sys.exit(main())

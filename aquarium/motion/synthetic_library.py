"""Segment libraries built without video: the default asset and the benchmarks' libraries.

:func:`swum_library` is real segmented motion: the procedural swimmer
(:class:`aquarium.swimmer.swimmer.Swimmer`) swims a seeded track and the segmentation of paper 4.1
(:func:`aquarium.motion.segmentation.segment_track`) cuts it, exactly as a captured track would
be. Its segments look like captured ones: turns begin slow and end fast, glides the reverse, and
most change depth a little. (The hand-constructed library of the tests is in
``tests/motion_fixtures.py``.)
"""

from __future__ import annotations

from importlib import resources

import numpy as np

from aquarium.errors import AquariumError
from aquarium.motion.library import SegmentLibrary, read_library
from aquarium.motion.segmentation import segment_track
from aquarium.pose import PoseTrack
from aquarium.tank import DEFAULT_TANK, Tank

# The library `aquarium synth` and the benchmarks use when none is given, inside the package
# (built by tools/build_default_library.py from swum_library).
DEFAULT_LIBRARY_ASSET = "default-library.json"

FPS = 30.0


def swum_library(
    n_frames: int = 6000,
    seed: int = 1,
    body_length_m: float = 0.2,
    tank: Tank = DEFAULT_TANK,
    fps: float = FPS,
    n_speed_bins: int = 3,
) -> SegmentLibrary:
    """Swim one fish for ``n_frames`` frames (seeded) and segment its track (paper 4.1).

    Parameters
    ----------
    n_frames : frames to swim; a few thousand give a library with every kind of segment.
    seed : the swimmer's seed (the same seed, the same library).
    body_length_m : the fish's body length, stored as the library's (m).
    tank, fps : where and at which frame rate it swims.
    n_speed_bins : equal-width speed bins of the library (as ``aquarium segment``).
    """
    # Imported here: the swimmer is only needed to build this library.
    from aquarium.swimmer.swimmer import Swimmer

    swimmer = Swimmer(1, tank=tank, body_length=body_length_m, fps=fps, seed=seed)
    poses = swimmer.run(n_frames)[:, 0]  # (n_frames, 9)
    frame = np.arange(n_frames)
    track = PoseTrack(poses=poses, time_s=frame / fps, frame=frame)
    return segment_track(
        track,
        source_file=f"swimmer-seed{seed}-poses.csv",
        n_speed_bins=n_speed_bins,
        body_length_m=body_length_m,
    )


def read_default_library() -> SegmentLibrary:
    """The packaged default library (``assets/default-library.json``, shipped as
    ``aquarium.assets``), found through importlib.resources so that it works from a wheel as
    well as from a checkout."""
    resource = resources.files("aquarium.assets") / DEFAULT_LIBRARY_ASSET
    with resources.as_file(resource) as path:
        return read_library(path)


def default_library_for_benchmarks() -> tuple[SegmentLibrary, str]:
    """The packaged default library and its name or, where the asset is missing (a checkout
    that has not built it), the same kind of library swum and segmented in memory."""
    try:
        return read_default_library(), DEFAULT_LIBRARY_ASSET
    except AquariumError:
        return swum_library(), "swum_library() (asset missing)"

"""The shipped library from real video (assets/zebrafish-library.json, built by
tools/build_real_library.py from ../shared/data/zebrapheno3d): it loads, holds segments of
every label it claims, carries the filmed larva's body, names its source and keeps the
source's MIT licence notice, and the scheduler swims on it."""

from __future__ import annotations

from collections import Counter
from pathlib import Path

import numpy as np

from aquarium.motion.library import LABELS, read_library
from aquarium.motion.scheduler import Scheduler

ROOT = Path(__file__).resolve().parents[1]
ASSET = ROOT / "assets" / "zebrafish-library.json"


def test_the_real_library_loads_with_its_labels_body_and_provenance():
    library = read_library(ASSET)
    labels = Counter(segment.label for segment in library.segments)
    assert labels and set(labels) <= set(LABELS)
    for label in labels:
        assert all(len(s.poses) >= 2 for s in library.segments if s.label == label)
    # A larva: a body of a few millimetres (the README: about 4 mm), at the video's 30 fps.
    assert 2.5e-3 < library.shape.length < 5e-3 and abs(library.fps - 30.0) < 1e-6
    provenance = library.provenance
    assert provenance["top"] == "well_G2_downsample.mp4"
    assert provenance["side"] == "well_G1_downsample.mp4"
    assert "ZebraPheno3D" in provenance["source"]
    assert provenance["licence"].startswith("MIT License")
    assert "Copyright (c) 2025 Haitao Chen" in provenance["licence"]
    assert "shall be included in all" in provenance["licence"]
    assert 0 <= provenance["first_frame"] < provenance["last_frame"] < 300


def test_the_scheduler_swims_on_the_real_library():
    scheduler = Scheduler(read_library(ASSET), 3, seed=0)
    for _ in range(300):
        g = scheduler.advance()[:, :3]
        assert np.all(scheduler.tank.contains(g))
    assert scheduler.fallbacks == 0

"""Time per frame to advance 10, 30, 100, 1 000 and 10 000 fish; prints one JSON line.

The main figures are for the hand-constructed test library (comparable with earlier runs);
``default_library`` repeats them for the packaged default library
(``assets/default-library.json``, segmented from the procedural swimmer: captured-like
motion with short segments, so more fish choose a next segment each frame; built the same way
in memory if the asset is missing). ``fallbacks`` counts selections, over all runs, where not
even a recovery path fitted (the scheduler's last resort, which the tank rule should never need;
expected 0), and ``recoveries`` those where no random choice passed the table test and a
recovery move was taken. Avoidance and the collision response are on (the defaults): in
crowds they work on a budget on one frame in ``CROWD_EVERY`` each, so the mean per frame
(``ms_per_frame_mean``) is quoted beside the median. 30 and 100 fish are what the window
usually shows.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import numpy as np

from aquarium.motion.graph import build_graph
from aquarium.motion.scheduler import Scheduler
from aquarium.motion.synthetic_library import default_library_for_benchmarks

# The constructed library is a test fixture.
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from motion_fixtures import constructed_library  # noqa: E402


def measure(graph) -> dict:
    result, mean, fallbacks, recoveries = {}, {}, 0, 0
    for k in (10, 30, 100, 1000, 10000):
        s = Scheduler(graph, k, seed=1)
        for _ in range(200):  # warm-up: spread the fish over their segments
            s.advance()
        times = []
        for _ in range(300):
            t = time.perf_counter()
            s.advance()
            times.append(time.perf_counter() - t)
        result[str(k)] = round(float(np.median(times)) * 1e3, 4)
        mean[str(k)] = round(float(np.mean(times)) * 1e3, 4)
        fallbacks += s.fallbacks
        recoveries += s.recoveries
    return {"ms_per_frame": result, "ms_per_frame_mean": mean,
            "segments": int(s.database.n_segments), "fallbacks": fallbacks,
            "recoveries": recoveries}


def main() -> None:
    constructed = measure(build_graph(constructed_library()))
    library, name = default_library_for_benchmarks()
    default = {"library": name, **measure(build_graph(library))}
    print(json.dumps({"benchmark": "scheduler", **constructed, "default_library": default}))


if __name__ == "__main__":
    main()

"""Frames to visit fixed control-point sets, greedy vs lookahead; prints one JSON line.

The main figures are for the hand-constructed test library; ``default_library`` repeats them
for the packaged default library (segmented from the procedural swimmer; built the same way in
memory if the asset is missing). With that library greedy is already close to the straight-line
time at the library's median speed, which leaves lookahead less to win there.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from aquarium.motion.graph import build_graph
from aquarium.motion.scheduler import Scheduler
from aquarium.motion.synthetic_library import default_library_for_benchmarks

# The constructed library and the control-point sets are test fixtures.
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
from motion_fixtures import CONTROL_SETS, START, constructed_library, frames_to_visit  # noqa: E402


def measure(graph) -> dict:
    frames, reached, fallbacks = {}, True, 0
    for planner in ("greedy", "lookahead"):
        total = 0
        for i, points in enumerate(CONTROL_SETS):
            s = Scheduler(graph, 1, seed=10 + i, start=START)
            total += frames_to_visit(s, points, planner)
            reached &= bool(s.target[0] == -1)
            fallbacks += s.fallbacks
        frames[planner] = total
    return {"frames": frames, "ratio": round(frames["lookahead"] / frames["greedy"], 4),
            "all_reached": reached, "fallbacks": fallbacks}


def main() -> None:
    constructed = measure(build_graph(constructed_library()))
    library, name = default_library_for_benchmarks()
    default = {"library": name, **measure(build_graph(library))}
    print(json.dumps({"benchmark": "steering", **constructed, "default_library": default}))


if __name__ == "__main__":
    main()

"""Frames to visit fixed control-point sets, greedy vs lookahead; prints one JSON line."""

from __future__ import annotations

import json

from aquarium.motion.graph import build_graph
from aquarium.motion.scheduler import Scheduler
from aquarium.motion.steering_sets import CONTROL_SETS, START, frames_to_visit
from aquarium.motion.synthetic_library import constructed_library


def main() -> None:
    graph = build_graph(constructed_library())
    frames, reached = {}, True
    for planner in ("greedy", "lookahead"):
        total = 0
        for i, points in enumerate(CONTROL_SETS):
            s = Scheduler(graph, 1, seed=10 + i, start=START)
            total += frames_to_visit(s, points, planner)
            reached &= bool(s.target[0] == -1)
        frames[planner] = total
    print(json.dumps({"benchmark": "steering", "frames": frames,
                      "ratio": round(frames["lookahead"] / frames["greedy"], 4),
                      "all_reached": reached}))


if __name__ == "__main__":
    main()

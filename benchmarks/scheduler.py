"""Time per frame to advance 10, 1 000 and 10 000 fish; prints one JSON line.

Also reports ``fallbacks``: selections, over all runs, where not even a recovery path fitted
(the scheduler's last resort, which the tank rule should never need; expected 0).
"""

from __future__ import annotations

import json
import time

import numpy as np

from aquarium.motion.graph import build_graph
from aquarium.motion.scheduler import Scheduler
from aquarium.motion.synthetic_library import constructed_library


def main() -> None:
    graph = build_graph(constructed_library())
    result, fallbacks = {}, 0
    for k in (10, 1000, 10000):
        s = Scheduler(graph, k, seed=1)
        for _ in range(200):  # warm-up: spread the fish over their segments
            s.advance()
        times = []
        for _ in range(300):
            t = time.perf_counter()
            s.advance()
            times.append(time.perf_counter() - t)
        result[str(k)] = round(float(np.median(times)) * 1e3, 4)
        fallbacks += s.fallbacks
    print(json.dumps({"benchmark": "scheduler", "ms_per_frame": result,
                      "segments": int(s.database.n_segments), "fallbacks": fallbacks}))


if __name__ == "__main__":
    main()

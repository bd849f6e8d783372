"""Speed of the fish body model; prints one JSON line.

Measures ``control_nets`` for many fish (the renderer's per-frame CPU work), the CPU
evaluation of a level-0 mesh, and one silhouette in a 640×480 view (the extractor calls it
thousands of times per frame). Usage: ``python benchmarks/body_speed.py [--fish N]``.
"""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from aquarium.body import FishModel
from aquarium.views import OrthoView


def best_ms(function, repeats: int) -> float:
    """Fastest of ``repeats`` runs in milliseconds (the least disturbed by other work)."""
    function()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return 1e3 * min(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--fish", type=int, default=1000)
    parser.add_argument("--repeats", type=int, default=30)
    args = parser.parse_args()
    rng = np.random.default_rng(7)
    model = FishModel()
    poses = np.zeros((args.fish, 9))
    poses[:, :3] = rng.uniform(-0.3, 0.3, (args.fish, 3))
    poses[:, 3:] = rng.uniform(-0.4, 0.4, (args.fish, 6))
    lengths = rng.uniform(0.05, 0.3, args.fish)
    nets = model.control_nets(poses, lengths)
    one = poses[0].copy()
    one[:3] = 0
    view_tank = OrthoView("top", (640, 480), (0.0, 0.0), 640 / 0.95)  # a whole-tank view
    view_close = OrthoView("top", (640, 480), (0.0, 0.0), 2000.0)  # the fish fills the view
    result = {
        "benchmark": "body_speed",
        "fish": args.fish,
        "control_nets_ms": round(
            best_ms(lambda: model.control_nets(poses, lengths), args.repeats), 3
        ),
        "evaluate_level0_100_fish_ms": round(
            best_ms(lambda: model.mesh(0).evaluate(nets[:100]), args.repeats), 3
        ),
        "silhouette_tank_view_ms": round(
            best_ms(lambda: model.silhouette(one, view_tank), args.repeats * 5), 3
        ),
        "silhouette_close_view_ms": round(
            best_ms(lambda: model.silhouette(one, view_close), args.repeats * 5), 3
        ),
        "triangles_per_level": [mesh.n_triangles for mesh in model.levels],
        "n_control": model.n_control,
    }
    print(json.dumps(result))


if __name__ == "__main__":
    main()

"""How alive the scheduled motion is; prints one JSON line.

- ``ks``: the two-sample Kolmogorov-Smirnov distance, per statistic of
  :mod:`aquarium.motion.motion_stats`, between a long walk (``WALK_FISH`` fish for
  ``WALK_FRAMES`` frames at the library's body length, free swimming, avoidance and the
  collision response on) and the library's own segment frames.
- ``overlap_pct``: the percentage of fish-pair frames with overlapping bodies
  (:mod:`aquarium.motion.body_clearance`) over 60 s of 10, 30 and 100 fish of 0.2 m in the
  default tank.
- ``depth_ratio``: mean frames to reach a control point 0.2 m above or below a fish (0.2 m away
  horizontally) over the mean frames to reach one at its own depth, the same horizontal offset
  (``DEPTH_TRIALS`` fish of each kind, each its own point, one scheduler without avoidance and
  the collision response so the trials do not meet); ``unreached`` counts trials that missed
  the ``DEPTH_LIMIT``. ``depth_floor`` is the ratio no planner can beat with the library: the
  vertical trials' mean of the fewest frames any chain of the library's moves needs to bring G
  to the point's height, less the arrival radius (horizontal motion, heading and the tank
  ignored; arrivals mid-move counted), over the level trials' mean frames.

The figures are for the packaged default library; ``other_library`` repeats them for a library
segmented from another swimmer track (``swum_library(seed=OTHER_SEED)``).
"""

from __future__ import annotations

import json

import numpy as np
from scipy.stats import ks_2samp

from aquarium.motion.body_clearance import overlap_fraction
from aquarium.motion.control_points import ARRIVE_RADIUS_M
from aquarium.motion.graph import build_graph
from aquarium.motion.motion_stats import STATISTICS, library_statistics, track_statistics
from aquarium.motion.scheduler import Scheduler
from aquarium.motion.scheduler_database import move_flip, move_segment
from aquarium.motion.synthetic_library import default_library_for_benchmarks, swum_library

WALK_FISH, WALK_FRAMES = 8, 3600
OVERLAP_SECONDS, OVERLAP_LENGTH = 60, 0.2
DEPTH_TRIALS, DEPTH_RISE, DEPTH_OFFSET, DEPTH_LIMIT = 24, 0.2, 0.2, 3000
OTHER_SEED = 7
# The depth trials share one scheduler but must not meet: no avoidance and no pushes.
SOLO = {"avoidance": False, "response": False}


def _walk(scheduler: Scheduler, frames: int) -> np.ndarray:
    return np.array([scheduler.advance().copy() for _ in range(frames)])


def ks_distances(graph) -> dict:
    s = Scheduler(graph, WALK_FISH, seed=1)
    synth = track_statistics(_walk(s, WALK_FRAMES), s.database.fps)
    source = library_statistics(graph.library)
    return {name: round(float(ks_2samp(synth[name], source[name]).statistic), 4)
            for name in STATISTICS}


def overlap_percent(graph) -> dict:
    out = {}
    for k in (10, 30, 100):
        s = Scheduler(graph, k, seed=2, body_length=OVERLAP_LENGTH)
        frames = _walk(s, int(OVERLAP_SECONDS * s.database.fps))
        out[str(k)] = round(100 * overlap_fraction(frames, s.body_length), 4)
    return out


def _height_floor(db, state: int, need: float, limit: int) -> int:
    """The fewest frames any chain of moves from joint ``state`` needs to raise G by ``need``
    (library m) at some frame, mid-move included (``limit`` if none does within it): the
    vertical problem alone, by dynamic programming over the moves' heights."""
    moves = np.arange(2 * db.n_segments)
    begin, end = db.move_begin_state(moves), db.move_end_state(moves)
    segment = move_segment(moves)
    frames = db.length[segment] - 1  # a move's last frame is the next one's first
    # Each move's height above its start, frame by frame (-inf past its end).
    height = (db.track[segment, :, 1] - db.track[segment, :1, 1]) * move_flip(moves)[:, None]
    along = np.arange(height.shape[1])
    height = np.where(along <= frames[:, None], height, -np.inf)
    # best[s, t]: the highest G at a segment end in joint state s within t frames.
    best = np.full((db.n_states, limit + 1), -np.inf)
    best[state] = 0.0
    for t in range(limit + 1):
        if t:
            best[:, t] = best[:, t - 1]
            fits = frames <= t
            np.maximum.at(best[:, t], end[fits], best[begin[fits], t - frames[fits]]
                          + height[fits, frames[fits]])
        k = along[: t + 1]
        if np.any(best[begin][:, t - k] + height[:, k] >= need):
            return t
    return limit


def _depth_trials(graph, rise: float, seed: int) -> tuple[float, int, float]:
    """Mean frames for DEPTH_TRIALS fish to reach points ``rise`` m above their start (0 for
    level, negative below) and DEPTH_OFFSET m away horizontally; how many missed; and the mean
    of the trials' floors (:func:`_height_floor`, from each fish's first planned state)."""
    probe = Scheduler(graph, 1, body_length=OVERLAP_LENGTH)
    lower, upper = probe.lower[0], probe.upper[0]
    rng = np.random.default_rng(seed)
    starts, points = [], []
    while len(starts) < DEPTH_TRIALS:
        start = rng.uniform(lower, upper)
        # The vertical trials' heights, so that a level trial starts where a vertical one did.
        sign = rng.choice([-1.0, 1.0])
        start[1] = rng.uniform(lower[1], upper[1] - DEPTH_RISE)
        if sign < 0:
            start[1] += DEPTH_RISE
        angle = rng.uniform(-np.pi, np.pi)
        point = start + DEPTH_OFFSET * np.array([np.cos(angle), 0.0, np.sin(angle)])
        point[1] = start[1] + sign * rise
        if np.all((point >= lower) & (point <= upper)):
            starts.append(start)
            points.append(point)
    s = Scheduler(graph, DEPTH_TRIALS, seed=seed, body_length=OVERLAP_LENGTH,
                  start=np.array(starts), **SOLO)
    db = s.database
    floors = []
    for fish, point in enumerate(points):
        s.queue_point(fish, point)
        climb = point[1] - s.next_origin[fish, 1]
        state = int(db.move_end_state(s.moves[fish : fish + 1])[0])
        if climb < 0:  # a dive is the mirrored climb
            state = int(db.mirror_state[state])
        need = (abs(climb) - ARRIVE_RADIUS_M) / s.scale[fish]
        floors.append(int(s._end_row[fish] - s._row[fish])
                      + _height_floor(db, state, need, DEPTH_LIMIT))
    done = np.full(DEPTH_TRIALS, DEPTH_LIMIT)
    for frame in range(1, DEPTH_LIMIT + 1):
        s.advance()
        newly = (s.queues.visited > 0) & (done == DEPTH_LIMIT)
        done[newly] = frame
        if np.all(done < DEPTH_LIMIT):
            break
    return float(done.mean()), int(np.sum(done == DEPTH_LIMIT)), float(np.mean(floors))


def depth_ratio(graph) -> dict:
    vertical, missed_v, floor = _depth_trials(graph, DEPTH_RISE, seed=3)
    level, missed_l, _ = _depth_trials(graph, 0.0, seed=3)
    return {"depth_ratio": round(vertical / level, 3), "frames_vertical": round(vertical, 1),
            "frames_level": round(level, 1), "unreached": missed_v + missed_l,
            "depth_floor": round(floor / level, 3), "frames_vertical_floor": round(floor, 1)}


def measure(library) -> dict:
    graph = build_graph(library)
    return {"ks": ks_distances(graph), "overlap_pct": overlap_percent(graph),
            **depth_ratio(graph)}


def main() -> None:
    library, name = default_library_for_benchmarks()
    result = {"benchmark": "fidelity", "library": name, **measure(library)}
    result["other_library"] = {"library": f"swum_library(seed={OTHER_SEED})",
                               **measure(swum_library(seed=OTHER_SEED))}
    print(json.dumps(result))


if __name__ == "__main__":
    main()

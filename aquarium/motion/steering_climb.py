"""How soon a fish can change depth, per joint state: the lookahead planner's height estimate.

A segment changes G's height by a few centimetres at most, and the strong climbs lie in the
steep pitch classes (:mod:`aquarium.motion.graph`): a fish in a level or diving joint state
must first chain moves that pitch it up before it can climb fast. One best rate for every state
ignores that, and it is optimistic for every real chain, so a planner that compares chains of
different durations by it prefers the chains that end soonest (short near-level moves, taken
again and again, see ``docs/DESIGN.md``). The table here is the exact answer of the vertical
problem alone: ``climb[s, t]``, the greatest height gain (library units) a chain of moves from
joint state ``s`` can have made at a segment end within ``t`` frames, by dynamic programming
over the graph's moves (horizontal motion and the tank ignored, so it is still a lower bound on
the frames a real chain needs). A dive from ``s`` is the climb from its mirror state (mirroring
negates heights and pitch classes).
"""

from __future__ import annotations

import numpy as np

from aquarium.motion.scheduler_database import SegmentDatabase, move_flip, move_segment

# Frames the table spans (20 s at 30 fps: several times the longest climb across a tank);
# beyond it the estimate goes on at the best sustained rate.
CLIMB_HORIZON_FRAMES = 600


class ClimbTable:
    """Frames a fish needs to change its height, per joint state.

    Attributes
    ----------
    climb : (S, T + 1) float64, the greatest height gain (m at library scale) reachable from
        each joint state at a segment end within 0..T frames (non-decreasing in t; 0 at t = 0).
    rate : float, the best height gain per frame over the last half of the horizon (m per
        frame at library scale), for heights beyond the table.
    mirror : (S,) int64, the joint state a state becomes when mirrored.
    """

    def __init__(self, db: SegmentDatabase, horizon: int = CLIMB_HORIZON_FRAMES):
        moves = np.arange(2 * db.n_segments)
        begin, end = db.move_begin_state(moves), db.move_end_state(moves)
        segment = move_segment(moves)
        gain = db.end_position[segment, 1] * move_flip(moves)
        frames = db.length[segment] - 1  # a move's last frame is the next one's first
        climb = np.zeros((db.n_states, horizon + 1))
        for t in range(1, horizon + 1):
            climb[:, t] = climb[:, t - 1]
            fits = frames <= t
            reach = gain[fits] + climb[end[fits], t - frames[fits]]
            np.maximum.at(climb[:, t], begin[fits], reach)
        self.climb = climb
        half = horizon // 2
        self.rate = float(max((climb[:, horizon] - climb[:, half]).max() / (horizon - half),
                              1e-12))
        self.mirror = db.mirror_state
        # Rows made globally ascending (each row non-decreasing, offset past the one before),
        # so that one searchsorted answers every (state, height) query at once.
        self._span = float(climb.max()) + 1.0
        self._flat = (climb + self._span * np.arange(db.n_states)[:, None]).reshape(-1)

    def frames(self, state: np.ndarray, rise: np.ndarray) -> np.ndarray:
        """(n,) float64 frames for fish in joint states ``state`` (n,) to change their height by
        ``rise`` (n,) m at library scale, positive up, negative down: the fewest a chain of moves
        needs (to a segment end) within the horizon, beyond it the horizon and the rest at
        ``rate``."""
        state = np.where(rise < 0, self.mirror[state], state)
        height = np.abs(rise)
        width = self.climb.shape[1]
        top = self.climb[state, -1]
        query = np.minimum(height, top) + self._span * state
        t = np.searchsorted(self._flat, query, side="left") - width * state
        # More than the table's top takes longer than its horizon, then at the best rate.
        beyond = height > top
        return np.where(beyond, width - 1 + (height - top) / self.rate, t).astype(np.float64)

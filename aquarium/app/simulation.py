"""What the window simulates: fish scheduled from a segment library, stepped by a fixed clock.

No GL and no glfw here: the window hands :meth:`Simulation.update` the wall time of each drawn
frame and asks for the poses to draw. Fish keep a session-long id (for the pose log), their
recent past (for the panel's plots and the trail) and their control-point queues (in the
scheduler, paper 5.1).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from aquarium.app.clock import FixedClock
from aquarium.app.history import PoseHistory
from aquarium.app.pose_log import PoseLog
from aquarium.motion.library import SegmentLibrary
from aquarium.motion.scheduler import Scheduler
from aquarium.motion.source import ScheduledMotion
from aquarium.pose import POSITION, RY, wrap_angle
from aquarium.tank import DEFAULT_TANK, Tank

HISTORY_SECONDS = 10.0  # the panel plots and the trail reach this far back
MAX_FISH = 4096


class Simulation:
    """K scheduled fish and their clock.

    Parameters
    ----------
    library : the segment library the scheduler chains.
    n_fish : K at the start.
    tank : the tank.
    fish_length : body length (m) of every fish; None: the library's.
    seed : seeds the scheduler.
    record : keep a :class:`PoseLog` of every simulated frame (``--record-poses``).
    keep_out : optional (m, 2, 3) scenery boxes the fish keep out of (the scheduler's).
    """

    def __init__(
        self,
        library: SegmentLibrary,
        n_fish: int,
        *,
        tank: Tank = DEFAULT_TANK,
        fish_length: float | None = None,
        seed: int = 0,
        record: bool = False,
        keep_out: np.ndarray | None = None,
    ):
        self.library = library
        self.tank = tank
        self.fish_length = fish_length
        self.scheduler = Scheduler(library, n_fish, tank=tank, body_length=fish_length,
                                   seed=seed, keep_out=keep_out)
        # The window draws a MotionSource like `aquarium render`; it is always scheduled here,
        # because selection and control points need the scheduler behind it.
        self.motion = ScheduledMotion(self.scheduler)
        self.clock = FixedClock(fps=float(self.motion.fps))
        self.fish_ids = np.arange(n_fish, dtype=np.int64)
        self._next_id = n_fish
        self.roster = 0  # counts changes of the fish set (looks are re-uploaded on a change)
        self.history = PoseHistory(max(2, round(HISTORY_SECONDS * library.fps)), n_fish)
        self.log = PoseLog(library.fps) if record else None
        self._previous = self.scheduler.poses.copy()
        self._record_frame()

    # -- state -----------------------------------------------------------------------------

    @property
    def n_fish(self) -> int:
        return self.scheduler.n_fish

    @property
    def frame(self) -> int:
        """Simulated frames since the start."""
        return self.scheduler.frame_index

    @property
    def lengths(self) -> np.ndarray:
        """(K,) body lengths, metres."""
        return self.motion.lengths

    @property
    def poses(self) -> np.ndarray:
        """(K, 9) radians of the last simulated frame (reused; copy to keep)."""
        return self.scheduler.poses

    def draw_poses(self) -> np.ndarray:
        """(K, 9) the poses to draw now: the last two simulated frames interpolated by the
        clock's fraction, so motion is smooth when the window draws faster than the library's
        frame rate. Headings interpolate the short way round."""
        current = self.scheduler.poses
        t = self.clock.fraction if not self.clock.paused else 1.0
        if t >= 1.0 or len(self._previous) != len(current):
            return current.copy()
        delta = current - self._previous
        delta[:, RY] = wrap_angle(delta[:, RY])
        poses = self._previous + t * delta
        poses[:, RY] = wrap_angle(poses[:, RY])
        return poses

    # -- time ------------------------------------------------------------------------------

    def update(self, wall_seconds: float) -> int:
        """Advance by the wall time of one drawn frame; returns the frames simulated."""
        steps = self.clock.advance(wall_seconds)
        for _ in range(steps):
            self.step()
        return steps

    def step(self) -> None:
        """Simulate one frame."""
        np.copyto(self._previous, self.scheduler.poses)
        self.motion.step()
        self._record_frame()

    def _record_frame(self) -> None:
        poses = self.scheduler.poses
        self.history.append(poses)
        if self.log is not None:
            sched = self.scheduler
            self.log.append(self.frame, self.fish_ids, poses, sched.segment_ids, sched.labels,
                            sched.targets)

    # -- fish ------------------------------------------------------------------------------

    def set_fish_count(self, count: int) -> None:
        """Add fish at the end or remove the most recently added ones; the others swim on
        exactly as they would have."""
        count = int(np.clip(count, 0, MAX_FISH))
        k = self.n_fish
        if count > k:
            self.scheduler.add_fish(count - k, body_length=self.fish_length)
            new_ids = self._next_id + np.arange(count - k)
            self._next_id += count - k
            self.fish_ids = np.concatenate([self.fish_ids, new_ids])
            self.history.add_fish(count - k)
        elif count < k:
            gone = np.arange(count, k)
            self.scheduler.remove_fish(gone)
            self.fish_ids = self.fish_ids[:count]
            self.history.remove_fish(gone)
        if count != k:
            self.roster += 1
        self._previous = self.scheduler.poses.copy()

    # -- control points ------------------------------------------------------------------

    def swimmable(self, fish: int) -> tuple[np.ndarray, np.ndarray]:
        """(lower (3,), upper (3,)) metres: the box G of ``fish`` may visit (the tank minus
        the scheduler's wall margin, cleared of the scenery); control points outside it are
        refused."""
        return self.scheduler.lower[fish].copy(), self.scheduler.upper[fish].copy()

    def trail(self, fish: int) -> np.ndarray:
        """(n, 3) the recent positions of ``fish``, oldest first (NaN rows dropped)."""
        past = self.history.fish(fish)[:, POSITION]
        return past[~np.isnan(past).any(axis=1)]

    def write_log(self, path: str | Path) -> int:
        """Write the pose log (``--record-poses``); returns its row count."""
        if self.log is None:
            raise ValueError("this simulation keeps no pose log")
        return self.log.write(path)

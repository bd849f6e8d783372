"""One interface for whatever moves the fish: the window and ``aquarium render`` both draw a
:class:`MotionSource` and do not care whether the poses are scheduled from a segment library
(the paper's method, :class:`ScheduledMotion`), swum procedurally (:class:`SwimmerMotion`) or
read back from a ``poses.csv`` (:class:`RecordedMotion`).
"""

from __future__ import annotations

import os
from typing import Protocol, runtime_checkable

import numpy as np

from aquarium.errors import AquariumError
from aquarium.motion.scheduler import Scheduler
from aquarium.motion.swimmer import Swimmer

SINGLE_FRAME_FPS = 30.0


@runtime_checkable
class MotionSource(Protocol):
    """K fish moving frame by frame.

    ``n_fish`` K; ``lengths`` (K,) body lengths (m); ``fps`` frames per second of ``step``;
    ``step()`` advances one frame and returns the poses (K, 9), radians (the array may be reused
    by the next call: copy it to keep it); ``segment_ids`` and ``labels`` (K,), the library
    segment each fish is in and its label, or None where the motion has no segments.
    """

    @property
    def n_fish(self) -> int: ...

    @property
    def lengths(self) -> np.ndarray: ...

    @property
    def fps(self) -> float: ...

    def step(self) -> np.ndarray: ...

    @property
    def segment_ids(self) -> np.ndarray | None: ...

    @property
    def labels(self) -> np.ndarray | None: ...


class ScheduledMotion:
    """Fish chained from a segment library by a :class:`Scheduler` (exposed as ``scheduler``:
    control points, adding and removing fish). Its fps is the library's frame rate."""

    def __init__(self, scheduler: Scheduler):
        self.scheduler = scheduler

    @property
    def n_fish(self) -> int:
        return self.scheduler.n_fish

    @property
    def lengths(self) -> np.ndarray:
        return self.scheduler.body_length

    @property
    def fps(self) -> float:
        return self.scheduler.database.fps

    def step(self) -> np.ndarray:
        return self.scheduler.advance()

    @property
    def segment_ids(self) -> np.ndarray:
        return self.scheduler.segment_ids

    @property
    def labels(self) -> np.ndarray:
        return self.scheduler.labels


class SwimmerMotion:
    """The procedural swimmer (test motion with known ground truth, not the paper's method)."""

    def __init__(self, swimmer: Swimmer):
        self.swimmer = swimmer

    @property
    def n_fish(self) -> int:
        return self.swimmer.n_fish

    @property
    def lengths(self) -> np.ndarray:
        return self.swimmer.lengths

    @property
    def fps(self) -> float:
        return self.swimmer.fps

    def step(self) -> np.ndarray:
        return self.swimmer.step()

    segment_ids = None
    labels = None


class RecordedMotion:
    """Recorded frames (F, K, 9) radians played in order; after the last frame it holds it.

    ``lengths`` (K,) m or a scalar for every fish.
    """

    def __init__(self, frames: np.ndarray, fps: float, lengths: np.ndarray | float):
        frames = np.asarray(frames, dtype=np.float64)
        if frames.ndim != 3 or frames.shape[2] != 9 or not len(frames):
            raise AquariumError(f"recorded motion must be (frames, fish, 9), got {frames.shape}")
        self.frames = frames
        self._fps = float(fps)
        self._lengths = np.broadcast_to(np.asarray(lengths, dtype=np.float64),
                                        frames.shape[1:2]).copy()
        self.frame = -1  # the frame the last step returned

    @classmethod
    def read(cls, path: os.PathLike | str, lengths: np.ndarray | float) -> RecordedMotion:
        """The motion in a poses.csv (a ``fish`` column for several fish). A file of one frame
        has no frame rate; it plays at ``SINGLE_FRAME_FPS`` (it never changes anyway)."""
        from aquarium.pose import read_poses, track_by_fish

        track = read_poses(path)
        fps = track.fps if len(np.unique(track.time_s)) > 1 else SINGLE_FRAME_FPS
        return cls(track_by_fish(track, path), fps, lengths)

    @property
    def n_frames(self) -> int:
        return len(self.frames)

    @property
    def n_fish(self) -> int:
        return self.frames.shape[1]

    @property
    def lengths(self) -> np.ndarray:
        return self._lengths

    @property
    def fps(self) -> float:
        return self._fps

    def step(self) -> np.ndarray:
        self.frame = min(self.frame + 1, len(self.frames) - 1)
        return self.frames[self.frame]

    segment_ids = None
    labels = None

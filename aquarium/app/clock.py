"""A fixed-step simulation clock beside the wall clock.

The scheduler advances in whole frames of the library's frame rate; the window draws whenever
it can. Each drawn frame hands the clock the wall time that passed, scaled by the time scale;
the clock answers how many simulation frames to take now (at most ``max_steps``, so a stall
never turns into a burst that stalls again) and the ``fraction`` of the next frame already
elapsed, for interpolating the drawn poses. Time is injected, never read here, so tests step
it exactly.
"""

from __future__ import annotations

from dataclasses import dataclass

MAX_STEPS_PER_DRAW = 4  # more than this many frames behind: drop the rest of the backlog


@dataclass
class FixedClock:
    """Simulation frames at ``fps`` from wall-clock seconds.

    ``time_scale`` multiplies wall time (0.25 = quarter speed); ``paused`` stops the frames
    except single steps (:meth:`request_step`). ``frames`` counts the frames taken.
    """

    fps: float
    time_scale: float = 1.0
    paused: bool = False
    max_steps: int = MAX_STEPS_PER_DRAW
    frames: int = 0
    dropped_s: float = 0.0  # simulation time dropped by the step cap
    _accumulated: float = 0.0  # simulation seconds not yet taken as frames
    _single_steps: int = 0

    @property
    def dt(self) -> float:
        """Seconds of simulation per frame."""
        return 1.0 / self.fps

    @property
    def fraction(self) -> float:
        """How far (0..1) the simulation is into the frame after the last one taken."""
        return min(self._accumulated / self.dt, 1.0)

    def request_step(self) -> None:
        """Take exactly one frame at the next :meth:`advance`, paused or not (``.``)."""
        self._single_steps += 1

    def advance(self, wall_seconds: float) -> int:
        """Frames to simulate now, after ``wall_seconds`` of wall time since the last call."""
        if wall_seconds < 0:
            raise ValueError(f"wall time went backwards by {-wall_seconds} s")
        steps = self._single_steps
        self._single_steps = 0
        if self.paused:
            self._accumulated = 0.0
        else:
            self._accumulated += wall_seconds * self.time_scale
            due = int(self._accumulated / self.dt)
            self._accumulated -= due * self.dt
            steps += due
        if steps > self.max_steps:
            self.dropped_s += (steps - self.max_steps) * self.dt
            steps = self.max_steps
        self.frames += steps
        return steps

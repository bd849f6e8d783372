"""A procedural carp: beat-and-glide swimming of K fish, one frame at a time.

Until segment libraries from video exist this makes the fish move, and it generates ground truth
for the video extractor, so it follows what filmed carp do rather than a sine wave on a stick:

- Bursts of tail beats: a carangiform wave travels head to tail through the bends a0..a3 with its
  amplitude growing towards the tail. Thrust balances quadratic drag at the speed
  ``U = f * A / St``, where ``A`` is the tail tip's peak-to-peak excursion computed from the bend
  kinematics (:mod:`aquarium.swimmer.swim_kinematics`), so steady swimming keeps its Strouhal
  number. The head yaws a little against the tail (recoil).
- Glides: the wave fades out into the basic posture of paper 4.1.1 (every bend within 4 degrees,
  then exactly zero, with no flicker in and out at the edges) and the speed decays under drag,
  for at least a few frames.
- Turns: the heading follows a raised-cosine yaw rate while the bends carry a bias to the turn's
  side, proportional to the yaw rate (a fish turning left bends into a C to its left). Away from
  walls a burst now and then turns of its own accord by a moderate angle (25-95 degrees).
- Depth: a goal height reached by pitching, which levels off at the goal.
- Walls, as carp in a tank meet them: a burst fades into a glide before the wall instead of
  turning inside it, and the burst after that glide turns by just what frees the way ahead
  (along the wall, or now and then a little further into open water); only a wall dead ahead
  with no room to either side forces a U-turn. A fish about to leave its box within a short
  look-ahead turns there and then (:mod:`aquarium.swimmer.swim_steering`); positions are never
  clamped.
- Start: spread over the tank and apart (:mod:`aquarium.swimmer.swim_start`), facing open water,
  about half of them mid-burst, so that the school does not beat in step.

All state is arrays over fish; :meth:`Swimmer.step` has no Python loop over fish.
"""

from __future__ import annotations

import math

import numpy as np

from aquarium.errors import AquariumError
from aquarium.pose import A0, A3, GX, GZ, RY, RZ, wrap_angle
from aquarium.swimmer.swim_kinematics import (
    head_recoil,
    joint_lag_for_wavelength,
    tail_excursion,
    wave_bends,
    wave_phasors,
)
from aquarium.swimmer.swim_start import open_headings, spread_positions
from aquarium.swimmer.swim_steering import (
    heading_towards,
    pitch_for_depth,
    raised_cosine_heading,
    turn_clearance,
    turn_shape,
    wall_ahead,
)
from aquarium.swimmer.swim_style import CARP, SwimStyle
from aquarium.tank import DEFAULT_TANK, Tank

LENGTH_VARIATION = 0.10
"""Per-fish body lengths vary by up to this fraction around the requested length."""

MIN_TURN_S = 0.3
"""No turn is quicker than this (s): even a small heading change takes a beat or so."""

MIN_FPS = 10.0
"""Below this the fastest tail beats (4.8 Hz) would alias between frames."""

AVOID_STEP_DEG = 15.0
"""Candidate avoidance turns are this far apart in heading change (each turn shifts the grid)."""

AVOID_JITTERS = 5
"""The grid of avoidance turn sizes comes shifted by this many fractions of a step."""


def _uniform(rng: np.random.Generator, bounds: tuple[float, float], size) -> np.ndarray:
    return rng.uniform(bounds[0], bounds[1], size)


class Swimmer:
    """K procedurally swimming fish in a tank.

    Parameters
    ----------
    n_fish : number of fish K (at least 1).
    tank : the tank; G stays ``style.margin_lengths`` body lengths inside it.
    body_length : metres; each fish varies by up to 10 % around it (exactly it for one fish).
    fps : frames per second of :meth:`step`, at least 10.
    seed : seeds ``np.random.default_rng``; the same seed gives the same swimming.
    style : the behaviour's numbers (:class:`SwimStyle`), carp beat-and-glide by default;
        ``CARP.steady()`` swims without glides, spontaneous turns or depth changes.

    Raises :class:`AquariumError` (one line) for a bad count, length or fps, and for a tank with
    no room for the fish to turn (:data:`ROOM_LENGTHS`: in the default tank, body lengths up
    to 0.255 m for several fish, 0.281 m for one).

    Attributes
    ----------
    lengths : (K,) float64, body length of each fish (m).
    margins : (K,) float64, how far G keeps from every wall, floor and surface (m).
    """

    def __init__(
        self,
        n_fish: int,
        tank: Tank = DEFAULT_TANK,
        body_length: float = 0.2,
        fps: float = 30.0,
        seed: int = 0,
        *,
        style: SwimStyle = CARP,
    ) -> None:
        if int(n_fish) != n_fish or n_fish < 1:
            raise AquariumError(
                f"number of fish must be a whole number of at least 1, got {n_fish}"
            )
        if not body_length > 0:
            raise AquariumError(f"body length must be positive, got {body_length} m")
        if not fps >= MIN_FPS:
            raise AquariumError(f"fps must be at least {MIN_FPS:g} to sample tail beats, got {fps}")
        k = int(n_fish)
        self.tank = tank
        self.fps = float(fps)
        self.style = style
        self._dt = 1.0 / self.fps
        self._rng = rng = np.random.default_rng(seed)
        s = style

        variation = 0.0 if k == 1 else LENGTH_VARIATION
        self.lengths = body_length * rng.uniform(1.0 - variation, 1.0 + variation, k)
        _check_tank_fits(tank, body_length, 1.0 + variation)
        self.margins = s.margin_lengths * self.lengths
        # G must keep its margin from the glass; steering aims to keep it in a box a buffer
        # smaller still (K, 3), so that a turn that has to cut a corner still has room.
        steer = (s.margin_lengths + s.buffer_lengths) * self.lengths[:, None]
        self._soft_lower = tank.lower + steer
        self._soft_upper = tank.upper - steer

        # Per-fish character.
        self._base_frequency = _uniform(rng, s.fish_frequency_hz, k)
        self._amplitudes = (
            np.radians(s.bend_amplitudes_deg) * _uniform(rng, s.fish_amplitude_scale, k)[:, None]
        )
        self._joint_lag = joint_lag_for_wavelength(_uniform(rng, s.fish_wavelength, k))
        self._strouhal = _uniform(rng, s.fish_strouhal, k)
        self._recoil_gain = np.full(k, s.recoil_gain)
        self._max_pitch = np.radians(_uniform(rng, s.fish_max_pitch_deg, k))
        # Tail excursion (in L) of each fish as a quadratic in the burst amplitude factor,
        # fitted to the kinematics at five factors once here, so that a burst's start only
        # evaluates it: coefficients (3, K), highest power first. (The excursion is smooth and
        # nearly linear in the factor: the fit is exact to far below a thousandth of L.)
        low, high = s.burst_amplitude_factor
        grid = np.linspace(low, high, 5) if high > low else np.array([low])
        on_grid = tail_excursion(
            (self._amplitudes[:, None, :] * grid[:, None]).reshape(-1, 4),
            np.repeat(self._joint_lag, grid.size),
            np.repeat(self._recoil_gain, grid.size),
        ).reshape(k, grid.size)
        vander = np.vander(grid, 3) if grid.size > 1 else np.array([[0.0, 0.0, 1.0]])
        self._excursion_fit = np.linalg.lstsq(vander, on_grid.T, rcond=None)[0]
        excursion = tail_excursion(self._amplitudes, self._joint_lag, self._recoil_gain)
        self._cruise_speed = self._base_frequency * excursion * self.lengths / self._strouhal
        self._drag_step = s.drag_per_length / self.lengths * self._dt  # quadratic drag * dt, 1/m
        self._bias_weights = (np.asarray(s.bias_weights) / np.sum(s.bias_weights))[:, None]
        self._peak_avoid_rate = 2.0 * math.radians(s.avoid_turn_rate_deg_s[1])
        self._lookahead_min = s.lookahead_lengths * self.lengths
        # The wave's largest bend at its quietest phase and at its loudest, at amplitude factor
        # 1 (K,) radians: they set the envelope levels at which the body leaves and enters the
        # basic posture (both scale with a burst's amplitude factor).
        sampled = np.abs(
            wave_bends(
                np.arange(64)[None, :] / 64, self._amplitudes[:, None, :], self._joint_lag[:, None]
            )
        ).max(axis=-1)
        self._quietest_peak = sampled.min(axis=-1)
        self._loudest_peak = self._amplitudes.max(axis=-1)
        self._basic_limit = math.radians(s.basic_posture_deg)
        # Candidate avoidance turns, C of them, ordered by the size of the heading change, then
        # by rate (gentlest first), then side. Sizes stand on a grid AVOID_STEP_DEG apart that
        # each turn shifts by one of AVOID_JITTERS fractions of a step (the last size, 180
        # degrees, stays), and either side may be tried first: 2J tables of changes (2J, C) and
        # of their shapes (2J, S, C), made once here, and the rate factors (1, C).
        factors = np.asarray(s.avoid_rate_factors, dtype=np.float64)
        steps = np.arange(1, int(round(180.0 / AVOID_STEP_DEG)) + 1, dtype=np.float64)
        shift = np.arange(AVOID_JITTERS) / AVOID_JITTERS
        sizes = steps[None, :] - np.where(steps == steps[-1], 0.0, shift[:, None])  # (J, steps)
        sizes = np.radians(AVOID_STEP_DEG) * np.repeat(sizes, 2 * factors.size, axis=1)
        sides = np.tile([1.0, -1.0], steps.size * factors.size)
        changes = np.concatenate([sizes * sides, -sizes * sides])  # (2J, C)
        self._avoid_changes = changes
        self._avoid_shapes = np.ascontiguousarray(turn_shape(changes).transpose(1, 0, 2))
        self._avoid_factors = np.tile(np.repeat(factors, 2), steps.size)[None, :]
        self._avoid_first_side = sides[None, :] > 0.0  # (1, C): on the side tried first
        self._side_tolerance = math.radians(s.avoid_side_tolerance_deg)
        self._overshoot_limit = math.radians(s.avoid_overshoot_limit_deg)

        # Motion state.
        # Start spread over the tank (inside every fish's steering box, apart from each other),
        # at varied depths, each facing a way with a glide's worth of open water ahead.
        self._position = spread_positions(
            rng, self._soft_lower.max(axis=0), self._soft_upper.min(axis=0), k
        )
        start_reach = self._cruise_speed * (s.lookahead_s + 1.0) + self._lookahead_min
        self._psi = wrap_angle(  # heading of the swimming path
            open_headings(rng, self._position, start_reach, self._soft_lower, self._soft_upper)
        )
        self._pitch = np.zeros(k)
        self._speed = self._cruise_speed * _uniform(rng, (0.5, 1.0), k)
        self._goal_height = self._position[:, 1].copy()
        # Burst: beat phase (cycles since the burst began), phase step per frame, the phase at
        # which the wave starts to fade, its envelope (0 straight .. 1 full), frequency, the
        # wave's phasors at factor 1 and for the burst ((4, K) each, joint-major so that per-joint
        # work is on contiguous rows) and the steady speed at which thrust balances drag.
        self._beating = np.zeros(k, bool)
        self._beat = np.zeros(k)
        self._beat_step = np.zeros(k)
        self._fade_start = np.zeros(k)
        self._envelope = np.zeros(k)
        self._frequency = self._base_frequency.copy()
        # What a fade from now and the shortest glide after it take, s.
        self._glide_time = s.ramp_out_beats / self._frequency + s.min_glide_frames * self._dt
        phasors = wave_phasors(self._amplitudes, self._joint_lag)  # (K, 2, 4)
        self._wave_cos = np.ascontiguousarray(phasors[:, 0, :].T)
        self._wave_sin = np.ascontiguousarray(phasors[:, 1, :].T)
        self._burst_cos = self._wave_cos.copy()
        self._burst_sin = self._wave_sin.copy()
        # Envelope under which the wave is a basic posture at every phase, over which it is one at
        # none, and whether the body has left the basic posture since the burst began.
        self._hold_level = np.zeros(k)
        self._leave_level = np.ones(k)
        self._left_basic = np.zeros(k, bool)
        self._steady_speed = self._cruise_speed.copy()
        # Glide: time left, frames so far (everyone starts in a glide of random remaining length).
        self._glide_left = _uniform(rng, (0.0, s.glide_s[1]), k)
        self._glide_frames = np.full(k, s.min_glide_frames)
        # Turn: whether, time since it began, duration, heading at its start, heading change.
        self._turning = np.zeros(k, bool)
        self._turn_time = np.zeros(k)
        self._turn_duration = np.ones(k)
        self._turn_start_psi = np.zeros(k)
        self._turn_change = np.zeros(k)
        # The burst's steady speed to return to when a braking (avoidance) turn ends, m/s.
        self._free_speed = self._steady_speed.copy()
        self._poses = np.zeros((k, 9))
        self._start_in_step(s.start_beating_share)

    def _start_in_step(self, share: float) -> None:
        """Put about ``share`` of the fish mid-burst at a drawn beat (the rest glide, each for a
        drawn time), so that the school does not beat in step, and write the first poses."""
        s, rng, k = self.style, self._rng, self.n_fish
        mid_burst = np.flatnonzero(rng.random(k) < share)
        if mid_burst.size:
            self._start_bursts(mid_burst)
            # Past the ramp-in, before the fade: the wave is at full strength and has left the
            # basic posture.
            u = rng.random(mid_burst.size)
            fade = self._fade_start[mid_burst]
            self._beat[mid_burst] = s.ramp_in_beats + u * (fade - s.ramp_in_beats)
            self._envelope[mid_burst] = 1.0
            self._left_basic[mid_burst] = True
            self._speed[mid_burst] = self._steady_speed[mid_burst] * _uniform(
                rng, (0.7, 1.0), mid_burst.size
            )
        angle = 2.0 * np.pi * self._beat
        full_wave = np.sin(angle) * self._burst_cos - np.cos(angle) * self._burst_sin
        bends = self._envelope * full_wave
        self._compose(bends, self._envelope * head_recoil(full_wave.T, s.recoil_gain))

    # -- public ---------------------------------------------------------------------------------

    @property
    def n_fish(self) -> int:
        return len(self.lengths)

    @property
    def poses(self) -> np.ndarray:
        """(K, 9) radians: the poses of the current frame (a copy)."""
        return self._poses.copy()

    def step(self) -> np.ndarray:
        """Advance one frame; return the new poses (K, 9), radians (angles), metres."""
        s, dt = self.style, self._dt

        # The burst: advance the beat; the envelope rises while driving and fades after.
        beating = self._beating
        self._beat += self._beat_step * beating
        driving = beating & (self._beat < self._fade_start)
        ramp = np.where(driving, 1.0 / s.ramp_in_beats, -1.0 / s.ramp_out_beats)
        envelope = np.clip(self._envelope + self._beat_step * ramp, 0.0, 1.0) * beating
        self._envelope = envelope
        ended = beating & ~driving & (envelope <= 0.0)
        if ended.any():
            self._end_bursts(np.flatnonzero(ended))

        # The turn: raised-cosine yaw rate, heading from its exact integral (no drift).
        turning = self._turning
        self._turn_time += dt * turning
        u = np.minimum(self._turn_time / self._turn_duration, 1.0)
        turned = self._turn_start_psi + self._turn_change * raised_cosine_heading(u)
        self._psi = np.where(turning, wrap_angle(turned), self._psi)
        yaw_rate = (turning * self._turn_change / self._turn_duration) * (
            1.0 - np.cos(2.0 * np.pi * u)
        )
        self._turning = turning & (u < 1.0)
        finished = turning & ~self._turning
        if finished.any():  # a braking turn is over: the burst drives on at its own speed
            self._steady_speed[finished] = self._free_speed[finished]

        # The body, joint-major (4, K): travelling wave plus the turning bias (a C towards the
        # turn's side). A_i sin(w - i lag) = sin(w) A_i cos(i lag) - cos(w) A_i sin(i lag).
        angle = 2.0 * np.pi * self._beat
        full_wave = np.sin(angle) * self._burst_cos - np.cos(angle) * self._burst_sin
        bias = self._bias_weights * np.clip(
            s.bias_per_yaw_rate_s * yaw_rate, -s.max_bias, s.max_bias
        )
        bends = envelope * full_wave + bias
        # Clean edges between beats and glides: a fading wave that has become a basic posture
        # is held under the limit from then on, and a starting wave that has left it is kept
        # out, each by one step of the envelope (a change of a few degrees in the bends).
        basic = np.abs(bends).max(axis=0) <= self._basic_limit
        hold = beating & ~driving & basic & (envelope > self._hold_level)
        leave = driving & ~basic & ~self._left_basic
        if hold.any() or leave.any():
            self._left_basic |= leave
            envelope = np.where(hold, self._hold_level, envelope)
            envelope = np.where(leave, np.maximum(envelope, self._leave_level), envelope)
            self._envelope = envelope
            bends = envelope * full_wave + bias
            basic = np.abs(bends).max(axis=0) <= self._basic_limit
        # Mid-burst, a turn's bias can cancel the wave at every joint for a frame; such a frame
        # would read as a glide. Push its largest bend just past the limit (by under 4 degrees).
        flicker = driving & self._left_basic & basic
        if flicker.any():
            fish = np.flatnonzero(flicker)
            joint = np.abs(bends[:, fish]).argmax(axis=0)
            sign = np.where(bends[joint, fish] < 0.0, -1.0, 1.0)
            bends[joint, fish] = sign * 1.05 * self._basic_limit
        recoil = envelope * head_recoil(full_wave.T, s.recoil_gain)

        # Speed: thrust from the beating tail against quadratic drag, less in sharp turns.
        # Semi-implicit step of dU/dt = c (thrust - U^2): exact for a glide, stable at any fps.
        braking = 1.0 - s.turn_braking * np.minimum(np.abs(yaw_rate) / self._peak_avoid_rate, 1.0)
        thrust = envelope * braking * self._steady_speed**2
        self._speed = (self._speed + self._drag_step * thrust) / (
            1.0 + self._drag_step * self._speed
        )

        # Depth by pitch, rate-limited and lagging like a real body would.
        wanted = pitch_for_depth(
            self._position[:, 1],
            self._goal_height,
            np.maximum(self._speed, 0.3 * self._cruise_speed),
            self._max_pitch,
            s.depth_time_constant_s,
        )
        follow = -math.expm1(-dt / s.pitch_time_constant_s)
        max_change = math.radians(s.pitch_rate_deg_s) * dt
        self._pitch += np.clip((wanted - self._pitch) * follow, -max_change, max_change)

        # G moves along the path (heading psi, pitch), the fish's +x axis; the head's recoil
        # yaw does not steer it.
        cos_psi, sin_psi = np.cos(self._psi), np.sin(self._psi)
        travel = self._speed * dt
        level = travel * np.cos(self._pitch)
        self._position[:, 0] += level * cos_psi
        self._position[:, 1] += travel * np.sin(self._pitch)
        self._position[:, 2] -= level * sin_psi

        gliding = ~self._beating
        self._glide_left -= dt * gliding
        self._glide_frames = (self._glide_frames + 1) * gliding

        self._compose(bends, recoil)
        self._decide(cos_psi, sin_psi)
        return self._poses.copy()

    def run(self, n_frames: int) -> np.ndarray:
        """Advance ``n_frames`` frames; return their poses, shape (n_frames, K, 9)."""
        out = np.empty((int(n_frames), self.n_fish, 9))
        for i in range(int(n_frames)):
            out[i] = self.step()
        return out

    # -- events ---------------------------------------------------------------------------------

    def _decide(self, cos_psi: np.ndarray, sin_psi: np.ndarray) -> None:
        """Start what the next frame does. ``cos_psi``, ``sin_psi`` (K,) of the present heading.

        Two look-aheads: the *reach* (a short one, which a fish must never swim into the wall
        within) and the *glide reach* (the reach plus what a burst fading out now and its
        shortest glide cover). A fish plans its bursts like a carp in a tank: a burst ends (its
        wave fades) when the wall is within the glide reach, so that a straight burst stays a
        straight burst; a glide that ends facing a wall within the glide reach starts a burst
        that turns away (by just what frees the way); other bursts turn of their own accord now
        and then or go straight. A wall within the reach of a beating fish makes it turn there
        and then (the safety net behind the planning).
        """
        s = self.style
        reach = self._speed * s.lookahead_s + self._lookahead_min
        glide_reach = reach + self._speed * self._glide_time
        lower, upper, position = self._soft_lower, self._soft_upper, self._position
        danger = wall_ahead(position, cos_psi, sin_psi, reach, lower, upper)
        near = wall_ahead(position, cos_psi, sin_psi, glide_reach, lower, upper)
        # A glide lasts at least a few frames, so that it is a clean run of basic postures.
        may_leave_glide = ~self._beating & (self._glide_frames >= s.min_glide_frames)
        glide_done = may_leave_glide & (
            (self._glide_left <= 0.0) | (self._speed < s.glide_end_speed * self._cruise_speed)
        )
        # A fading wave already held in the basic posture is not revived: the glide has begun.
        held = (self._beat >= self._fade_start) & (self._envelope <= self._hold_level)
        # (Only a wave that has left the basic posture fades: a burst is never a non-event.)
        driving = self._beating & (self._beat < self._fade_start) & ~self._turning
        fade = driving & near & ~danger & self._left_basic
        if fade.any():
            self._fade_start[fade] = self._beat[fade]
        avoid = danger & ~self._turning & self._beating & ~held
        start = glide_done | (near & may_leave_glide)
        if start.any():
            idx = np.flatnonzero(start)
            self._start_bursts(idx)
            planned = near[idx]
            if planned.any():
                self._start_avoid_turns(idx[planned], reach, glide_reach)
            spontaneous = idx[~planned]
            spontaneous = spontaneous[self._rng.random(spontaneous.size) < s.turn_probability]
            if spontaneous.size:
                self._start_spontaneous_turns(spontaneous, glide_reach)
        if avoid.any():
            self._start_avoid_turns(np.flatnonzero(avoid), reach, 2.0 * reach)

    def _start_bursts(self, idx: np.ndarray) -> None:
        """Start bursts for fish ``idx`` (M,): their beats, frequency, amplitude, the steady speed
        that goes with them (Strouhal), the envelope levels of the basic posture, and now and
        then a new swimming depth."""
        s, rng, m = self.style, self._rng, len(idx)
        self._beating[idx] = True
        self._beat[idx] = 0.0
        self._envelope[idx] = 0.0
        beats = rng.integers(s.burst_beats[0], s.burst_beats[1] + 1, m)
        self._fade_start[idx] = beats - s.ramp_out_beats
        frequency = self._base_frequency[idx] * _uniform(rng, s.burst_frequency_factor, m)
        frequency = np.clip(frequency, *s.frequency_limits_hz)
        self._frequency[idx] = frequency
        self._glide_time[idx] = s.ramp_out_beats / frequency + s.min_glide_frames * self._dt
        self._beat_step[idx] = frequency * self._dt
        factor = _uniform(rng, s.burst_amplitude_factor, m)
        self._burst_cos[:, idx] = self._wave_cos[:, idx] * factor
        self._burst_sin[:, idx] = self._wave_sin[:, idx] * factor
        excursion = self._excursion_at(idx, factor)
        self._hold_level[idx] = 0.98 * self._basic_limit / (self._loudest_peak[idx] * factor)
        self._leave_level[idx] = np.minimum(
            1.05 * self._basic_limit / (self._quietest_peak[idx] * factor), 1.0
        )
        self._left_basic[idx] = False
        self._steady_speed[idx] = frequency * excursion * self.lengths[idx] / self._strouhal[idx]
        new_depth = rng.random(m) < s.depth_change_probability
        goals = _uniform(rng, (0.0, 1.0), m)
        low, high = self._soft_lower[idx, 1], self._soft_upper[idx, 1]
        self._goal_height[idx] = np.where(
            new_depth, low + goals * (high - low), np.clip(self._goal_height[idx], low, high)
        )

    def _excursion_at(self, idx: np.ndarray, factor: np.ndarray) -> np.ndarray:
        """Tail excursion (M,) in L of fish ``idx`` (M,) beating at amplitude ``factor`` (M,),
        from the quadratic fitted to the kinematics."""
        high, middle, low = self._excursion_fit[:, idx]
        return (high * factor + middle) * factor + low

    def _end_bursts(self, idx: np.ndarray) -> None:
        """The wave of fish ``idx`` (M,) has faded out: they glide for a drawn time."""
        s = self.style
        self._beating[idx] = False
        self._envelope[idx] = 0.0
        self._glide_left[idx] = np.maximum(
            _uniform(self._rng, s.glide_s, len(idx)), s.min_glide_frames * self._dt
        )
        self._glide_frames[idx] = 0

    def _start_spontaneous_turns(self, idx: np.ndarray, reach: np.ndarray) -> None:
        """Turn by a drawn moderate angle, to a drawn side (more often the side with more open
        water), or failing that to the other side, or by half the angle (no less than the smallest
        size) either way: the first
        of these whose path and a straight run of the look-ahead after it stay in the steering
        box. A fish with none of them free swims straight on."""
        s, rng, m = self.style, self._rng, len(idx)
        size = np.radians(_uniform(rng, s.spontaneous_turn_deg, m))
        # The open side: towards the middle of the tank seen from the fish (left is positive).
        middle = 0.5 * (self._soft_lower[idx] + self._soft_upper[idx])
        towards_middle = wrap_angle(heading_towards(self._position[idx], middle) - self._psi[idx])
        side = np.where(towards_middle >= 0.0, 1.0, -1.0)
        side = np.where(rng.random(m) < s.open_side_preference, side, -side)
        half = np.maximum(0.5 * size, math.radians(s.spontaneous_turn_deg[0]))
        change = side[:, None] * np.stack([size, -size, half, -half], axis=1)  # (M, 4)
        rate = np.radians(_uniform(rng, s.spontaneous_turn_rate_deg_s, (m, 1)))
        clearance = self._turn_clearance(idx, turn_shape(change), change, rate, reach[idx])
        free = clearance >= 0.0
        turn = free.any(axis=1)
        first = np.argmax(free, axis=1)[turn]
        self._begin_turns(idx[turn], change[turn, first], rate[turn, 0])

    def _start_avoid_turns(self, idx: np.ndarray, reach: np.ndarray, room: np.ndarray) -> None:
        """Turn by just what frees the way ahead.

        Fish ``idx`` (M,) take the smallest heading change on a shifted grid of sizes (either
        side, the side tried first drawn), at the gentlest of the candidate rates, whose path
        and a straight run of ``room`` (K,) m after it stay in the steering box; failing that,
        the first whose path and a run of ``reach`` (K,) m do; failing that, the one that
        keeps farthest from the walls. Near a long wall that is the turn that brings the fish
        along it; only a wall dead ahead with no room to either side forces a U-turn.
        Avoidance turns brake: their beats do not speed the fish up, so their paths are
        planned at the present speed.
        """
        s, rng, m = self.style, self._rng, len(idx)
        base_rate = np.radians(_uniform(rng, s.avoid_turn_rate_deg_s, m))
        table = rng.integers(0, len(self._avoid_changes), m)  # grid shift and first side
        change = self._avoid_changes[table]  # (M, C)
        rate = base_rate[:, None] * self._avoid_factors
        runs = np.stack([reach[idx], room[idx]])  # (2, M)
        speed = self._speed[idx]
        shape = self._avoid_shapes[table].transpose(1, 0, 2)  # (S, M, C)
        clearance = self._turn_clearance(idx, shape, change, rate, runs, speed)
        safe, roomy = clearance[0] >= 0.0, clearance[1] >= 0.0
        # Either side, when the turns each way that free the way differ by little: the side
        # tried first (drawn) then wins, so that a fish along a wall does not circle the tank
        # the same way round for ever.
        size = np.abs(change)
        smallest = np.where(roomy, size, np.inf).min(axis=1, keepdims=True)
        first_side = roomy & self._avoid_first_side & (size <= smallest + self._side_tolerance)
        fallback = np.where(
            safe.any(axis=1), np.argmax(safe, axis=1), np.argmax(clearance[0], axis=1)
        )
        best = np.where(
            first_side.any(axis=1),
            np.argmax(first_side, axis=1),
            np.where(roomy.any(axis=1), np.argmax(roomy, axis=1), fallback),
        )
        # Now and then the fish turns on past what frees the way, out into open water rather
        # than along the wall: the largest roomy turn to the same side within a drawn extra.
        pick = np.arange(m)
        extra = np.radians(_uniform(rng, (0.0, s.avoid_overshoot_deg), m))
        over = np.flatnonzero(rng.random(m) < s.avoid_overshoot_probability)
        if over.size:
            chosen = change[over, best[over]]
            further = roomy[over] & (change[over] * chosen[:, None] > 0.0)
            limit = np.minimum(np.abs(chosen) + extra[over], self._overshoot_limit)
            further &= size[over] <= limit[:, None]
            largest = np.argmax(np.where(further, size[over], -1.0), axis=1)
            best[over] = np.where(further.any(axis=1), largest, best[over])
        self._begin_turns(idx, change[pick, best], rate[pick, best])
        # The turn's beats turn the fish without speeding it up.
        self._steady_speed[idx] = np.minimum(self._steady_speed[idx], speed)

    def _turn_clearance(
        self,
        idx: np.ndarray,
        shape: np.ndarray,
        change: np.ndarray,
        rate: np.ndarray,
        reach: np.ndarray,
        speed: np.ndarray | None = None,
    ) -> np.ndarray:
        """How far (M, C) m candidate turns of fish ``idx`` (M,) keep G inside the steering box
        (negative: they leave it). ``shape`` (S, M or 1, C) complex and ``change`` (M or 1, C) rad
        describe the turns, ``rate`` (M, 1 or C) rad/s their mean yaw rate; each is followed by
        a straight run of ``reach`` (M,) m, or several at once with ``reach`` (R, M), giving
        (R, M, C). The path is swum at ``speed`` (M,) m/s, by default the faster of the present
        speed and the burst's steady speed."""
        if speed is None:
            speed = np.maximum(self._speed[idx], self._steady_speed[idx])
        speed = speed[:, None]
        duration = np.maximum(np.abs(change) / rate, MIN_TURN_S)
        return turn_clearance(
            self._position[idx],
            self._psi[idx],
            shape,
            change,
            speed * duration,
            reach,
            self._soft_lower[idx],
            self._soft_upper[idx],
        )

    def _begin_turns(self, idx: np.ndarray, change: np.ndarray, mean_rate: np.ndarray) -> None:
        """Start turns by ``change`` (radians) at ``mean_rate`` (rad/s), lengthening the burst so
        that the turn ends before the wave fades out."""
        if idx.size == 0:
            return
        duration = np.maximum(np.abs(change) / mean_rate, MIN_TURN_S)
        self._turning[idx] = True
        self._turn_time[idx] = 0.0
        self._turn_duration[idx] = duration
        self._turn_start_psi[idx] = self._psi[idx]
        self._turn_change[idx] = change
        self._free_speed[idx] = self._steady_speed[idx]
        turn_end = self._beat[idx] + duration * self._frequency[idx]
        self._fade_start[idx] = np.maximum(self._fade_start[idx], turn_end)

    # -- output ---------------------------------------------------------------------------------

    def _compose(self, bends: np.ndarray, recoil: np.ndarray) -> None:
        """Write the poses: G, heading (path plus ``recoil`` (K,)), pitch, ``bends`` (4, K)."""
        poses = self._poses
        poses[:, GX : GZ + 1] = self._position
        poses[:, RY] = wrap_angle(self._psi + recoil)
        poses[:, RZ] = self._pitch
        poses[:, A0 : A3 + 1] = bends.T


ROOM_LENGTHS = (1.6, 2.0, 1.5)
"""Body lengths of the longest fish that a tank needs across its shorter side, along its longer
side, and high. G keeps half a body length from every wall, and a U-turn between the long
walls needs about a body length more; with less, fish were seen to push over their margin."""


def _check_tank_fits(tank: Tank, body_length: float, longest_factor: float) -> None:
    """One line unless the tank leaves the longest fish room to turn (:data:`ROOM_LENGTHS`).

    ``longest_factor`` is how much longer than ``body_length`` the longest fish may be.
    """
    short, long = sorted((tank.width, tank.depth))
    across, along, high = ROOM_LENGTHS
    fits = min(short / across, long / along, tank.height / high) / longest_factor
    if body_length > fits:
        # Rounded down to three digits, so that the length the message offers does fit.
        unit = 10.0 ** (math.floor(math.log10(fits)) - 2)
        fits = math.floor(fits / unit) * unit
        longest = body_length * longest_factor
        varied = f" (up to {longest:.3g} m with the variation)" if longest_factor > 1.0 else ""
        raise AquariumError(
            f"tank {tank.width:g}x{tank.height:g}x{tank.depth:g} m is too small for fish of "
            f"{body_length:g} m{varied}: they need {across:g} body lengths across, {along:g} "
            f"along and {high:g} high; at most {fits:.3g} m fits"
        )

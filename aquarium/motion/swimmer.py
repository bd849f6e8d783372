"""A procedural carp: beat-and-glide swimming of K fish, one frame at a time.

Until segment libraries from video exist this makes the fish move, and it generates ground truth
for the video extractor, so it follows what filmed carp do rather than a sine wave on a stick:

- Bursts of tail beats: a carangiform wave travels head to tail through the bends a0..a3 with its
  amplitude growing towards the tail. Thrust balances quadratic drag at the speed
  ``U = f * A / St``, where ``A`` is the tail tip's peak-to-peak excursion computed from the bend
  kinematics (:mod:`aquarium.motion.swim_kinematics`), so steady swimming keeps its Strouhal
  number. The head yaws a little against the tail (recoil).
- Glides: the wave fades out into the basic posture of paper 4.1.1 (every bend within 4 degrees,
  then exactly zero, with no flicker in and out at the edges) and the speed decays under drag,
  for at least a few frames.
- Turns: the heading follows a raised-cosine yaw rate while the bends carry a bias to the turn's
  side, proportional to the yaw rate (a fish turning left bends into a C to its left).
- Depth: a goal height reached by pitching, which levels off at the goal.
- Walls: a fish that would leave its box within a short look-ahead turns towards a safe heading
  (:mod:`aquarium.motion.swim_steering`); positions are never clamped.

All state is arrays over fish; :meth:`Swimmer.step` has no Python loop over fish.
"""

from __future__ import annotations

import math

import numpy as np

from aquarium.errors import AquariumError
from aquarium.motion.swim_kinematics import (
    head_recoil,
    joint_lag_for_wavelength,
    tail_excursion,
    wave_bends,
    wave_phasors,
)
from aquarium.motion.swim_steering import (
    heading_towards,
    pitch_for_depth,
    raised_cosine_heading,
    turn_clearance,
    turn_shape,
    wall_ahead,
)
from aquarium.motion.swim_style import CARP, SwimStyle
from aquarium.pose import A0, A3, GX, GZ, RY, RZ, wrap_angle
from aquarium.tank import DEFAULT_TANK, Tank

LENGTH_VARIATION = 0.10
"""Per-fish body lengths vary by up to this fraction around the requested length."""

MIN_TURN_S = 0.3
"""No turn is quicker than this (s): even a small heading change takes a beat or so."""

MIN_FPS = 10.0
"""Below this the fastest tail beats (4.8 Hz) would alias between frames."""

# Candidate heading changes for an avoidance turn, tried smallest first (degrees, both sides:
# a U-turn to the left and one to the right sweep opposite sides).
_AVOID_ANGLES = np.radians([30, -30, 60, -60, 90, -90, 120, -120, 150, -150, 180, -180.0])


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
    no room for the fish to turn (2 body lengths across one way, 3 the other, 1.5 high).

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
        _check_tank_fits(tank, body_length * (1.0 + variation))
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
        # Candidate avoidance turns (1, C): every angle at every rate factor, gentlest first.
        factors = np.asarray(s.avoid_rate_factors)
        self._avoid_changes = np.tile(_AVOID_ANGLES, factors.size)[None, :]
        self._avoid_factors = np.repeat(factors, _AVOID_ANGLES.size)[None, :]
        self._avoid_shapes = turn_shape(self._avoid_changes)  # (S, 1, C) complex

        # Motion state.
        # Start in the middle of the steering box, heading mostly along the tank's length (x),
        # so that no fish begins with a wall right in front of it.
        self._position = (
            _uniform(rng, (0.25, 0.75), (k, 3)) * (self._soft_upper - self._soft_lower)
            + self._soft_lower
        )
        self._psi = wrap_angle(  # heading of the swimming path
            rng.integers(0, 2, k) * math.pi + _uniform(rng, (-0.4, 0.4), k)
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
        self._poses = np.zeros((k, 9))
        self._compose(np.zeros((4, k)), np.zeros(k))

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
        """Start what the next frame does: bursts (a glide is over, or a wall is ahead) and turns
        (spontaneous at a burst's start, or away from a wall). ``cos_psi``, ``sin_psi`` (K,) of
        the present heading."""
        s = self.style
        reach = self._speed * s.lookahead_s + self._lookahead_min
        danger = wall_ahead(
            self._position, cos_psi, sin_psi, reach, self._soft_lower, self._soft_upper
        )
        # A glide lasts at least a few frames, so that it is a clean run of basic postures.
        may_leave_glide = ~self._beating & (self._glide_frames >= s.min_glide_frames)
        glide_done = may_leave_glide & (
            (self._glide_left <= 0.0) | (self._speed < s.glide_end_speed * self._cruise_speed)
        )
        # A fading wave already held in the basic posture is not revived: the glide has begun.
        held = (self._beat >= self._fade_start) & (self._envelope <= self._hold_level)
        avoid = danger & ~self._turning & ((self._beating & ~held) | may_leave_glide)
        start = glide_done | (avoid & may_leave_glide)
        if start.any():
            self._start_bursts(np.flatnonzero(start))
            spontaneous = np.flatnonzero(start & ~avoid)
            spontaneous = spontaneous[self._rng.random(spontaneous.size) < s.turn_probability]
            if spontaneous.size:
                self._start_spontaneous_turns(spontaneous, reach)
        if avoid.any():
            self._start_avoid_turns(np.flatnonzero(avoid), reach)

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
        """Turn towards a fresh goal point in the tank if it lies off to a side and the turn
        (and a straight run after it) keeps the fish inside its steering box."""
        s, rng = self.style, self._rng
        low, high = self._soft_lower[idx], self._soft_upper[idx]
        goal = low + _uniform(rng, (0.0, 1.0), (len(idx), 3)) * (high - low)
        change = wrap_angle(heading_towards(self._position[idx], goal) - self._psi[idx])
        limit = math.radians(s.max_spontaneous_turn_deg)
        change = np.clip(change, -limit, limit)[:, None]  # (M, 1): one candidate each
        rate = np.radians(_uniform(rng, s.spontaneous_turn_rate_deg_s, (len(idx), 1)))
        clearance = self._turn_clearance(idx, turn_shape(change), change, rate, reach[idx])
        keep = (clearance >= 0.0) & (np.abs(change) >= math.radians(s.min_turn_deg))
        keep = keep[:, 0]
        self._begin_turns(idx[keep], change[keep, 0], rate[keep, 0])

    def _start_avoid_turns(self, idx: np.ndarray, reach: np.ndarray) -> None:
        """Turn by the smallest candidate angle, at the gentlest candidate rate, whose path and
        a straight run after it of twice the look-ahead stay in the steering box (one turn, not
        a zigzag of small ones); failing that, a run of the look-ahead; failing that, by the
        angle and rate that keep farthest from the walls."""
        s = self.style
        m = len(idx)
        base_rate = np.radians(_uniform(self._rng, s.avoid_turn_rate_deg_s, m))
        # Candidates (M, C), gentlest rate first and within it the smallest angle first.
        rate = base_rate[:, None] * self._avoid_factors
        runs = np.stack([reach[idx], 2.0 * reach[idx]])  # (2, M)
        clearance = self._turn_clearance(idx, self._avoid_shapes, self._avoid_changes, rate, runs)
        safe, roomy = clearance[0] >= 0.0, clearance[1] >= 0.0
        best = np.where(
            roomy.any(axis=1),
            np.argmax(roomy, axis=1),
            np.where(safe.any(axis=1), np.argmax(safe, axis=1), np.argmax(clearance[0], axis=1)),
        )
        self._begin_turns(idx, self._avoid_changes[0, best], rate[np.arange(m), best])

    def _turn_clearance(
        self,
        idx: np.ndarray,
        shape: np.ndarray,
        change: np.ndarray,
        rate: np.ndarray,
        reach: np.ndarray,
    ) -> np.ndarray:
        """How far (M, C) m candidate turns of fish ``idx`` (M,) keep G inside the steering box
        (negative: they leave it). ``shape`` (S, M or 1, C) complex and ``change`` (M or 1, C) rad
        describe the turns, ``rate`` (M, 1 or C) rad/s their mean yaw rate; each is followed by
        a straight run of ``reach`` (M,) m, or several at once with ``reach`` (R, M), giving
        (R, M, C). The path is swum at the faster of the present speed and the burst's steady
        speed."""
        speed = np.maximum(self._speed[idx], self._steady_speed[idx])[:, None]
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


def _check_tank_fits(tank: Tank, longest: float) -> None:
    """One line unless the tank leaves the longest fish room to turn.

    G keeps half a body length from every wall, and a U-turn sweeps about two thirds of a body
    length sideways: the tank needs 2 body lengths across one way, 3 the other (room to come
    out of a turn), and 1.5 high. Smaller tanks were seen to push fish over their margin.
    """
    short, long = sorted((tank.width, tank.depth))
    if short < 2.0 * longest or long < 3.0 * longest or tank.height < 1.5 * longest:
        raise AquariumError(
            f"tank {tank.width:g}x{tank.height:g}x{tank.depth:g} m is too small for fish up to "
            f"{longest:.3g} m long: it needs 2 and 3 body lengths across and 1.5 high"
        )

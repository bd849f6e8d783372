"""How the procedural swimmer behaves: the numbers behind beat-and-glide carp swimming.

Ranges are ``(low, high)`` tuples drawn uniformly, per fish (``fish_*``) once, or per burst, turn
or glide each time one starts. Values come from what carp and goldfish show in the literature on
fish swimming: tail beats of 1-5 Hz with a peak-to-peak tail excursion of about a fifth of the
body length, a Strouhal number of 0.2-0.4 in steady swimming, a body wave about one body length
long, routine turns at one to a few hundred degrees per second.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

Range = tuple[float, float]


@dataclass(frozen=True)
class SwimStyle:
    """Parameters of :class:`aquarium.swimmer.swimmer.Swimmer`. Angles in degrees, times in s."""

    # -- the body wave ------------------------------------------------------------------------
    fish_frequency_hz: Range = (1.1, 1.9)
    """Each fish's cruising tail-beat frequency."""
    burst_frequency_factor: Range = (0.85, 1.25)
    """Per burst, times the fish's frequency (faster bursts accelerate harder)."""
    frequency_limits_hz: Range = (1.2, 4.8)
    bend_amplitudes_deg: tuple[float, float, float, float] = (3.5, 6.0, 9.5, 14.0)
    """Amplitude of a0..a3 at scale 1: small at the head, largest at the tail (carangiform)."""
    fish_amplitude_scale: Range = (0.9, 1.1)
    burst_amplitude_factor: Range = (0.92, 1.08)
    fish_wavelength: Range = (0.85, 0.95)
    """Body wavelength in body lengths; sets the phase lag between neighbouring joints."""
    fish_strouhal: Range = (0.28, 0.36)
    """Steady swimming speed is ``f * A / St`` with A the tail tip's peak-to-peak excursion."""
    recoil_gain: float = 0.3
    """Head yaw (radians) per body length of lateral tail offset: the head is not a fixed stick."""

    # -- beat and glide -----------------------------------------------------------------------
    burst_beats: tuple[int, int] = (2, 3)
    """Whole beats per burst, inclusive; the last beat fades the wave out to a straight body."""
    ramp_in_beats: float = 0.5
    ramp_out_beats: float = 1.0
    start_beating_share: float = 0.5
    """About this share of the fish start mid-burst, the rest in a glide (not all in step)."""
    glide_s: Range = (0.35, 1.4)
    basic_posture_deg: float = 4.0
    """Paper 4.1.1: a basic posture has every bend within this; glides are basic postures and
    beats leave them, with no flicker between the two at a burst's start or end."""
    min_glide_frames: int = 5
    """A glide is never shorter than this many frames (clean basic postures to cut at)."""
    glide_end_speed: float = 0.35
    """A glide also ends when the speed drops under this fraction of the fish's cruising speed."""
    drag_per_length: float = 1.5
    """Quadratic drag ``dU/dt = -k U^2 / L``: with k = 1.5 a glide halves its speed in ~0.7 L/U."""

    # -- turns --------------------------------------------------------------------------------
    turn_probability: float = 0.35
    """Chance that a burst away from walls turns of its own accord (if the turn has room)."""
    spontaneous_turn_deg: Range = (25.0, 95.0)
    """Size of a turn of the fish's own accord: moderate, as carp in a tank mostly turn."""
    open_side_preference: float = 0.7
    """Chance that a turn of the fish's own accord goes to the side facing the tank's middle."""
    spontaneous_turn_rate_deg_s: Range = (70.0, 160.0)
    """Mean yaw rate of a turn; the rate follows a raised cosine peaking at twice the mean."""
    avoid_turn_rate_deg_s: Range = (150.0, 220.0)
    avoid_rate_factors: tuple[float, ...] = (1.0, 1.6)
    """A turn away from a wall tries these multiples of its drawn rate, gentlest first."""
    avoid_side_tolerance_deg: float = 40.0
    """A turn away from a wall goes to a drawn side if that costs at most this much more turn."""
    avoid_overshoot_probability: float = 0.4
    avoid_overshoot_deg: float = 60.0
    """With that chance a turn away from a wall goes on by up to this much more (if there is
    room): out into open water instead of along the wall."""
    avoid_overshoot_limit_deg: float = 100.0
    """...but never to a turn larger than this: a sharp turn is what a wall forces, no more."""
    bias_per_yaw_rate_s: float = 0.12
    """Turning bias summed over the four bends (rad) per rad/s of yaw rate: a C towards the turn."""
    bias_weights: tuple[float, float, float, float] = (0.2, 0.25, 0.25, 0.3)
    max_bias_deg: float = 70.0
    turn_braking: float = 0.6
    """Thrust lost at the peak yaw rate of an avoidance turn (fish slow down in sharp turns)."""

    # -- staying in the tank ------------------------------------------------------------------
    margin_lengths: float = 0.5
    """G stays this many body lengths inside every wall, floor and surface."""
    buffer_lengths: float = 0.1
    """Steering starts this far inside the margin."""
    lookahead_s: float = 0.4
    lookahead_lengths: float = 0.2

    # -- depth --------------------------------------------------------------------------------
    depth_change_probability: float = 0.3
    """Chance per burst of picking a new swimming depth."""
    fish_max_pitch_deg: Range = (15.0, 25.0)
    pitch_rate_deg_s: float = 40.0
    pitch_time_constant_s: float = 0.3
    depth_time_constant_s: float = 1.5

    @property
    def max_bias(self) -> float:
        """Largest total turning bias, radians."""
        return math.radians(self.max_bias_deg)

    def steady(self) -> SwimStyle:
        """This style swimming without pause: no glides, no spontaneous turns or depth changes.

        Walls still make the fish turn; use a large tank to watch steady swimming.
        """
        return replace(
            self, burst_beats=(10**6, 10**6), turn_probability=0.0, depth_change_probability=0.0
        )


CARP = SwimStyle()
"""The default: a carp cruising by beat-and-glide."""

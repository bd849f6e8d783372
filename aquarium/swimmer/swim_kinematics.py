"""Midline kinematics of the swimmer: the body wave in the bends and where it puts the tail tip.

Only what the swimmer needs to couple speed to the tail beat: the lateral (left/right) geometry of
the skeleton of DESIGN.md in the fish's horizontal plane. Joints sit at 0, 2, 3, 4, 5 and 7
sevenths of the body length L from the snout; G is joint 2 and the tail tip is joint 7, so behind
G come the links 2-3, 3-4, 4-5 (L/7 each) and the tail link 5-7 (2L/7). A bend ``a_i`` is the
angle at joint ``2 + i`` between the link in front of it and the link behind it; a positive bend
swings the part behind it towards the fish's left.

Offsets are given in a 2-D frame whose first axis points forward along the head and whose second
points to the fish's left, in units of the body length.
"""

from __future__ import annotations

import numpy as np

from aquarium.body.skeleton import JOINT_STATIONS

LINKS_BEHIND_G = np.diff(JOINT_STATIONS)[1:]
"""(4,) lengths of the links 2-3, 3-4, 4-5, 5-7 as fractions of the body length."""

JOINT_SPACING = float(JOINT_STATIONS[2] - JOINT_STATIONS[1])
"""Distance between consecutive bend joints (2, 3, 4, 5) as a fraction of the body length."""

_CUMULATE = np.triu(np.ones((4, 4)))
"""``bends @ _CUMULATE`` sums each bend with those in front of it (a cumsum that is one matmul)."""


def wave_phasors(amplitudes: np.ndarray, joint_lag: np.ndarray) -> np.ndarray:
    """Constant parts of the body wave, (..., 2, 4): ``A_i cos(i lag)`` and ``A_i sin(i lag)``.

    ``amplitudes`` (..., 4) radians of a0..a3; ``joint_lag`` (...,) radians of wave phase by which
    each joint lags the one in front of it. With these, :func:`wave_bends_from_phasors` needs
    one sine and one cosine per fish instead of one per joint.
    """
    lags = np.asarray(joint_lag, dtype=np.float64)[..., None] * np.arange(4)
    return np.stack([amplitudes * np.cos(lags), amplitudes * np.sin(lags)], axis=-2)


def wave_bends_from_phasors(phase: np.ndarray, phasors: np.ndarray) -> np.ndarray:
    """The wave (..., 4) radians at ``phase`` (...,) cycles, from :func:`wave_phasors` (..., 2, 4).

    With ``w = 2 pi phase``: ``A_i sin(w - i lag) = sin(w) A_i cos(i lag) - cos(w) A_i sin(i lag)``.
    """
    angle = 2.0 * np.pi * np.asarray(phase, dtype=np.float64)[..., None]
    return np.sin(angle) * phasors[..., 0, :] - np.cos(angle) * phasors[..., 1, :]


def wave_bends(phase: np.ndarray, amplitudes: np.ndarray, joint_lag: np.ndarray) -> np.ndarray:
    """The travelling body wave in the bends, without any turning bias.

    Parameters
    ----------
    phase : (...,) tail-beat phase in cycles (one cycle is one full left-right beat).
    amplitudes : (..., 4) radians, amplitude of a0..a3.
    joint_lag : (...,) radians of wave phase by which each joint lags the one in front of it.

    Returns
    -------
    (..., 4) radians: ``amplitudes[i] * sin(2 pi phase - i * joint_lag)``.
    """
    return wave_bends_from_phasors(phase, wave_phasors(amplitudes, joint_lag))


def joint_lag_for_wavelength(wavelength: np.ndarray | float) -> np.ndarray:
    """Phase lag (radians) between neighbouring bend joints for a body ``wavelength`` (in L)."""
    return 2.0 * np.pi * JOINT_SPACING / np.asarray(wavelength, dtype=np.float64)


def tail_offset(bends: np.ndarray) -> np.ndarray:
    """Tail tip relative to G in the head frame, (..., 2) forward/left, in body lengths.

    ``bends`` (..., 4) radians. Each link behind G points backwards, turned right of the head's
    direction by the sum of the bends in front of it (a left bend swings the rest to the left).
    """
    swing = bends @ _CUMULATE
    forward = -(np.cos(swing) @ LINKS_BEHIND_G)
    left = np.sin(swing) @ LINKS_BEHIND_G
    return np.stack([forward, left], axis=-1)


BEND_LEVERS = np.cumsum(LINKS_BEHIND_G[::-1])[::-1]
"""(4,) body lengths from each bend joint to the tail tip: the tail tip's lateral offset per
radian of each bend, for small bends."""


def head_recoil(bends: np.ndarray, gain: np.ndarray | float) -> np.ndarray:
    """Yaw of the head about the swimming path (radians, positive left), shape (...,).

    A free-swimming body keeps its mean axis on the path: when the tail is out to the left the
    head turns a little to the left too (and the other way round). We make the recoil
    proportional to the tail tip's lateral offset in the head frame, linearised for small bends
    (``bends`` (..., 4) radians dotted with :data:`BEND_LEVERS`), ``gain`` radians per body
    length of offset.
    """
    return np.asarray(gain) * (bends @ BEND_LEVERS)


def tail_tip_in_path_frame(bends: np.ndarray, recoil: np.ndarray) -> np.ndarray:
    """Tail tip relative to G, (..., 2) forward/left in body lengths, in the frame of the path.

    The head (and the whole chain with it) is turned by ``recoil`` (...,) radians to the left of
    the swimming path.
    """
    offset = tail_offset(bends)
    c, s = np.cos(recoil), np.sin(recoil)
    return np.stack(
        [c * offset[..., 0] - s * offset[..., 1], s * offset[..., 0] + c * offset[..., 1]], -1
    )


def tail_excursion(
    amplitudes: np.ndarray,
    joint_lag: np.ndarray,
    recoil_gain: np.ndarray,
    samples: int = 64,
) -> np.ndarray:
    """Peak-to-peak lateral excursion of the tail tip over one steady beat, in body lengths.

    Computed from the kinematics (bend wave -> head recoil -> tail tip in the path frame) by
    sampling one beat cycle, so it holds whatever the amplitudes and lag are.

    Parameters
    ----------
    amplitudes : (M, 4) radians.
    joint_lag : (M,) radians.
    recoil_gain : (M,) radians per body length (see :func:`head_recoil`).

    Returns
    -------
    (M,) peak-to-peak excursion as a fraction of the body length.
    """
    phase = np.arange(samples) / samples
    bends = wave_bends(
        phase[None, :], amplitudes[:, None, :], np.asarray(joint_lag)[:, None]
    )  # (M, samples, 4)
    recoil = head_recoil(bends, np.asarray(recoil_gain)[:, None])
    lateral = tail_tip_in_path_frame(bends, recoil)[..., 1]
    return np.ptp(lateral, axis=-1)

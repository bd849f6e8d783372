"""The scheduler's segment database: the core segments packed as struct-of-arrays, and *moves*.

As in a motion-matching database, every kept segment is a slice of one ``(total_frames, 9)``
pose array (``offset``, ``length``), and everything selection needs per segment is precomputed
in arrays indexed by core position: where it ends, how it turns, which speed bins it joins, and a
conservative footprint (a subsample of its G positions plus the radius that covers the frames in
between) for the tank test.

A *move* is a core segment placed either as captured or mirrored vertically (product decision):
the mirrored segment has its G height change and its pitch negated (``y -> -y``, ``rz -> -rz``),
so a climb becomes the matching dive. Its horizontal path, heading, bends and speeds are those
of the captured segment, so it joins the graph at the same speed bins (the speed-bin rule is
about horizontal speed) and at the negated pitch classes (the graph's joint states,
:mod:`aquarium.motion.graph`). Why: in captured motion nearly every segment changes depth a little,
so no chain of segments repeats at a constant height; with mirroring, a chain followed by its
mirror image returns exactly to the height it started from, which is what lets the tank rule
prove that a fish can circle for ever (:mod:`aquarium.motion.scheduler_recovery`), and it doubles
the vertical choices the random walk and steering have. Moves are encoded as integers
``2 * segment + mirrored`` (see :func:`move_segment`, :func:`move_flip`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aquarium.motion.graph import SegmentGraph, move_states
from aquarium.pose import GY, POSITION, RY, RZ, rotate_y

# Every this many frames one G position goes into a segment's footprint (and always the last).
FOOTPRINT_STRIDE = 3


def move_segment(move: np.ndarray) -> np.ndarray:
    """Core segment (...,) int64 of moves (...,) ``2 * segment + mirrored``."""
    return move >> 1


def move_mirrored(move: np.ndarray) -> np.ndarray:
    """(...,) bool: the move places its segment mirrored vertically."""
    return (move & 1).astype(bool)


def move_flip(move: np.ndarray) -> np.ndarray:
    """(...,) float64, +1 for a captured move, -1 for a mirrored one (the factor on y and rz)."""
    return 1.0 - 2.0 * (move & 1)


@dataclass
class SegmentDatabase:
    """Packed core segments. All positions are local (first pose at the origin, heading 0) and
    in library units (metres at the library's body length), as captured (not mirrored).

    Attributes
    ----------
    poses : (F, 9) float64, radians; segment c is ``poses[offset[c] : offset[c] + length[c]]``.
    offset, length : (C,) int64.
    ids : (C,) int64 library ids; labels : (C,) str.
    begin_bin, end_bin : (C,) int64 speed bins (as in the graph).
    begin_state, end_state, mirror_state, state_start, state_moves : the graph's joint states
        and successor lists per begin state (see SegmentGraph); selection works per state.
    end_position : (C, 3) float64, G at the last frame (m).
    end_heading : (C,) float64, ry at the last frame (rad), unwrapped.
    begin_pitch, end_pitch : (C,) float64, rz at the first and last frame (rad).
    y_low, y_high : (C,) float64, lowest and highest G height over the segment's frames (m).
    reach : (C,) float64, largest horizontal distance of any frame's G from the start (m).
    track : (C, L, 3) float64, G at every frame, padded by repeating the last frame (m).
    footprint : (C, S, 3) float64, G at frames 0, STRIDE, 2 STRIDE, ..., last (padded by
        repeating the last position).
    footprint_radius : (C,) float64, every frame's G lies within this distance of a footprint
        point of its segment (m).
    max_step : float, largest per-frame G displacement in the core (m).
    fps : float, frames per second; body_length_m : float, the library's body length (m).
    """

    poses: np.ndarray
    offset: np.ndarray
    length: np.ndarray
    ids: np.ndarray
    labels: np.ndarray
    begin_bin: np.ndarray
    end_bin: np.ndarray
    begin_state: np.ndarray
    end_state: np.ndarray
    mirror_state: np.ndarray
    state_start: np.ndarray
    state_moves: np.ndarray
    end_position: np.ndarray
    end_heading: np.ndarray
    begin_pitch: np.ndarray
    end_pitch: np.ndarray
    y_low: np.ndarray
    y_high: np.ndarray
    reach: np.ndarray
    track: np.ndarray
    footprint: np.ndarray
    footprint_radius: np.ndarray
    max_step: float
    fps: float
    body_length_m: float

    @property
    def n_segments(self) -> int:
        return len(self.offset)

    @property
    def n_states(self) -> int:
        return len(self.state_start) - 1

    def move_begin_state(self, move: np.ndarray) -> np.ndarray:
        """Joint states (...,) where moves (...,) begin (mirrored: the mirrored state)."""
        return move_states(self.begin_state, self.mirror_state, move)

    def move_end_state(self, move: np.ndarray) -> np.ndarray:
        """Joint states (...,) where moves (...,) end."""
        return move_states(self.end_state, self.mirror_state, move)

    def segment_poses(self, c: int) -> np.ndarray:
        """(length[c], 9) local poses of core segment ``c``."""
        return self.poses[self.offset[c] : self.offset[c] + self.length[c]]

    def move_end_position(self, move: np.ndarray) -> np.ndarray:
        """(..., 3) local G at the last frame of moves (...,) (y negated when mirrored)."""
        end = self.end_position[move_segment(move)]
        end[..., 1] *= move_flip(move)
        return end


def place_move_points(points: np.ndarray, move: np.ndarray, start: np.ndarray,
                      cos: np.ndarray, sin: np.ndarray, scale: np.ndarray) -> np.ndarray:
    """(n, S, 3) m world points of moves ``move`` (n,): their segments' local ``points``
    (n, S, 3) (library units; y negated for mirrored moves) turned by the heading (cos, sin
    (n,)), scaled by ``scale`` (n,) and placed at G ``start`` (n, 3)."""
    local = points * np.stack([np.ones(len(move)), move_flip(move), np.ones(len(move))],
                              axis=-1)[:, None, :]
    return start[:, None, :] + scale[:, None, None] * rotate_y(local, cos[:, None],
                                                               sin[:, None])


def _footprint(positions: np.ndarray, stride: int) -> tuple[np.ndarray, float]:
    """Subsampled G positions (s, 3) and the radius covering every frame from them (m)."""
    picks = np.unique(np.r_[np.arange(0, len(positions), stride), len(positions) - 1])
    samples = positions[picks]
    gaps = np.linalg.norm(positions[:, None, :] - samples[None, :, :], axis=-1).min(axis=1)
    return samples, float(gaps.max())


def build_database(graph: SegmentGraph, stride: int = FOOTPRINT_STRIDE) -> SegmentDatabase:
    """Pack the core segments of ``graph`` into a :class:`SegmentDatabase`."""
    library = graph.library
    segments = [library.segments[i] for i in graph.core]
    poses = [np.asarray(s.poses, dtype=np.float64) for s in segments]
    length = np.array([len(p) for p in poses], dtype=np.int64)
    offset = np.concatenate([[0], np.cumsum(length)[:-1]]).astype(np.int64)
    packed = np.concatenate(poses, axis=0)

    samples, radius = zip(*(_footprint(p[:, POSITION], stride) for p in poses), strict=True)
    width = max(len(s) for s in samples)
    footprint = np.stack(
        [np.concatenate([s, np.repeat(s[-1:], width - len(s), 0)]) for s in samples]
    )
    frames = np.minimum(np.arange(length.max())[None, :], length[:, None] - 1)  # (C, L)
    steps = np.concatenate([np.linalg.norm(np.diff(p[:, POSITION], axis=0), axis=1) for p in poses])
    return SegmentDatabase(
        poses=packed,
        offset=offset,
        length=length,
        ids=np.array([s.id for s in segments], dtype=np.int64),
        labels=np.array([s.label for s in segments]),
        begin_bin=graph.begin_bin.copy(),
        end_bin=graph.end_bin.copy(),
        begin_state=graph.begin_state.copy(),
        end_state=graph.end_state.copy(),
        mirror_state=graph.mirror_state.copy(),
        state_start=graph.state_start.copy(),
        state_moves=graph.state_moves.copy(),
        end_position=np.stack([p[-1, POSITION] for p in poses]),
        end_heading=np.array([p[-1, RY] for p in poses]),
        begin_pitch=np.array([p[0, RZ] for p in poses]),
        end_pitch=np.array([p[-1, RZ] for p in poses]),
        y_low=np.array([p[:, GY].min() for p in poses]),
        y_high=np.array([p[:, GY].max() for p in poses]),
        reach=np.array([np.hypot(p[:, 0], p[:, 2]).max() for p in poses]),
        track=packed[offset[:, None] + frames][..., POSITION],
        footprint=footprint,
        footprint_radius=np.array(radius),
        max_step=float(steps.max()),
        fps=float(library.fps),
        body_length_m=float(library.body_length_m),
    )

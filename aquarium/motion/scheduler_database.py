"""The scheduler's segment database: the core segments packed as struct-of-arrays.

As in a motion-matching database, every kept segment is a slice of one ``(total_frames, 9)``
pose array (``offset``, ``length``), and everything selection needs per segment is precomputed
in arrays indexed by core position: where it ends, how it turns, which speed bins it joins, and a
conservative footprint (a subsample of its G positions plus the radius that covers the frames in
between) for the tank test.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from aquarium.motion.graph import SegmentGraph
from aquarium.pose import POSITION, RY

# Every this many frames one G position goes into a segment's footprint (and always the last).
FOOTPRINT_STRIDE = 3


@dataclass
class SegmentDatabase:
    """Packed core segments. All positions are local (first pose at the origin, heading 0) and
    in library units (metres at the library's body length).

    Attributes
    ----------
    poses : (F, 9) float64, radians; segment c is ``poses[offset[c] : offset[c] + length[c]]``.
    offset, length : (C,) int64.
    ids : (C,) int64 library ids; labels : (C,) str.
    begin_bin, end_bin : (C,) int64 speed bins (as in the graph).
    bin_start, members : the graph's successor lists per begin bin (see SegmentGraph).
    end_position : (C, 3) float64, G at the last frame (m).
    end_heading : (C,) float64, ry at the last frame (rad), unwrapped.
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
    bin_start: np.ndarray
    members: np.ndarray
    end_position: np.ndarray
    end_heading: np.ndarray
    footprint: np.ndarray
    footprint_radius: np.ndarray
    max_step: float
    fps: float
    body_length_m: float

    @property
    def n_segments(self) -> int:
        return len(self.offset)

    def segment_poses(self, c: int) -> np.ndarray:
        """(length[c], 9) local poses of core segment ``c``."""
        return self.poses[self.offset[c] : self.offset[c] + self.length[c]]

    def successor_count(self, c: np.ndarray) -> np.ndarray:
        """(n,) number of segments that may follow each core segment in ``c`` (n,)."""
        b = self.end_bin[c]
        return self.bin_start[b + 1] - self.bin_start[b]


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
    steps = np.concatenate([np.linalg.norm(np.diff(p[:, POSITION], axis=0), axis=1) for p in poses])
    return SegmentDatabase(
        poses=packed,
        offset=offset,
        length=length,
        ids=np.array([s.id for s in segments], dtype=np.int64),
        labels=np.array([s.label for s in segments]),
        begin_bin=graph.begin_bin.copy(),
        end_bin=graph.end_bin.copy(),
        bin_start=graph.bin_start.copy(),
        members=graph.members.copy(),
        end_position=np.stack([p[-1, POSITION] for p in poses]),
        end_heading=np.array([p[-1, RY] for p in poses]),
        footprint=footprint,
        footprint_radius=np.array(radius),
        max_step=float(steps.max()),
        fps=float(library.fps),
        body_length_m=float(library.body_length_m),
    )

"""The segment library: motion segments cut from a captured track, and ``library.json``.

A segment (paper 4.1) is a stretch of a captured pose track that starts and ends in a basic
posture, labelled ``deceleration``, ``acceleration``, ``left_turn`` or ``right_turn``. Its poses
are stored in the local frame of its first pose (paper 4.1.4), so that the scheduler can place it
at the end of any previous segment with one rigid transform (paper 4.2.1).

File format (JSON, angles in degrees like ``poses.csv``)::

    {"format": "aquarium-segments", "version": 1, "fps": 30.0, "body_length_m": 0.2,
     "speed_bins": [0.0, 0.05, 0.1, 0.15],
     "segments": [{"id": 0, "label": "deceleration",
                   "source": {"file": "poses.csv", "first_frame": 12, "last_frame": 20},
                   "v_begin": 0.081, "v_end": 0.064,
                   "poses": [[gx, gy, gz, ry_deg, rz_deg, a0_deg, a1_deg, a2_deg, a3_deg], ...]},
                  ...]}

``source`` may also carry ``"fish"``, the value of the track's ``fish`` column. Positions are
rounded to micrometres, angles to 1e-4 degree, speeds to micrometres per second.

Two optional keys follow the segments: ``"shape"``, the filmed fish's calibrated body
(:mod:`aquarium.body.shape_file`), and ``"provenance"``, an object of text or numbers saying
where the capture came from (e.g. the videos and their frame range).
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass

import numpy as np

from aquarium.body.shape import FishShape
from aquarium.body.shape_file import shape_document, shape_from_document
from aquarium.errors import AquariumError
from aquarium.fileio import atomic_text, read_json
from aquarium.pose import ANGLES, POSITION, RY, from_file_units, to_file_units

LABELS = ("deceleration", "acceleration", "left_turn", "right_turn")
FORMAT = "aquarium-segments"
VERSION = 1

# Decimal places kept in the file: metres to µm, degrees to 1e-4, m/s to µm/s.
_POSITION_DECIMALS = 6
_ANGLE_DECIMALS = 4
_SPEED_DECIMALS = 6
# The first pose of a segment must sit at the origin with heading 0, within the rounding above.
_ORIGIN_TOLERANCE_M = 10.0**-_POSITION_DECIMALS
_ORIGIN_TOLERANCE_DEG = 10.0**-_ANGLE_DECIMALS


@dataclass(eq=False)
class Segment:
    """One motion segment.

    Attributes
    ----------
    id : unique within its library.
    label : one of :data:`LABELS`.
    source_file : the ``poses.csv`` it was cut from.
    first_frame, last_frame : inclusive frame numbers of the source track.
    v_begin, v_end : horizontal (xz) speed of G at the first and last frame, m/s.
    poses : (n, 9) float64, radians, relative to the first pose: G moved to the origin and
        rotated into the first heading frame (``R_y(-ry0)``), ``ry`` relative (first row 0) and
        continuous (no wrap inside a segment); ``rz`` and ``a0..a3`` as captured.
    fish : the source track's ``fish`` column value, or None for a single-fish track.
    """

    id: int
    label: str
    source_file: str
    first_frame: int
    last_frame: int
    v_begin: float
    v_end: float
    poses: np.ndarray
    fish: str | None = None

    @property
    def n_frames(self) -> int:
        return int(self.last_frame - self.first_frame + 1)


@dataclass(eq=False)
class SegmentLibrary:
    """Segments cut from one capture, with the speed bins that decide which may follow which.

    Attributes
    ----------
    fps : frame rate of the source track (frames per second); segment poses are one per frame.
    body_length_m : the body length the track was captured at (metres).
    speed_bins : (B+1,) float64, bin edges in m/s, strictly increasing.
    segments : the segments, in the order of the file.
    shape : the filmed fish's calibrated body, when the track came from the extractor.
    provenance : where the capture came from (e.g. the videos and frame range), if known:
        names -> strings or numbers.
    """

    fps: float
    body_length_m: float
    speed_bins: np.ndarray
    segments: list[Segment]
    shape: FishShape | None = None
    provenance: dict | None = None

    def speed_bin(self, speed: np.ndarray | float) -> np.ndarray | int:
        """Index of the speed bin holding ``speed`` (m/s, any shape), clipped into ``0..B-1``.

        A speed on an inner edge belongs to the bin above it; speeds below the first edge or
        above the last go to the first or last bin. Returns an int for a scalar speed, else an
        int64 array of the same shape.
        """
        n_bins = len(self.speed_bins) - 1
        index = np.searchsorted(self.speed_bins, speed, side="right") - 1
        index = np.clip(index, 0, n_bins - 1)
        return int(index) if np.ndim(speed) == 0 else index.astype(np.int64)

    @property
    def v_begin(self) -> np.ndarray:
        """(K,) begin speeds of the segments, m/s."""
        return np.array([s.v_begin for s in self.segments], dtype=np.float64)

    @property
    def v_end(self) -> np.ndarray:
        """(K,) end speeds of the segments, m/s."""
        return np.array([s.v_end for s in self.segments], dtype=np.float64)


# --------------------------------------------------------------------------------------------
# writing


def _round(value: float, decimals: int) -> float:
    # Adding 0.0 turns -0.0 into 0.0 so that an origin reads as 0.0 in the file.
    return round(float(value), decimals) + 0.0


def _pose_rows(poses: np.ndarray) -> list[list[float]]:
    values = to_file_units(poses)
    rows = []
    for row in values:
        rows.append(
            [_round(v, _POSITION_DECIMALS) for v in row[POSITION]]
            + [_round(v, _ANGLE_DECIMALS) for v in row[ANGLES]]
        )
    return rows


def _segment_document(segment: Segment) -> dict:
    poses = np.asarray(segment.poses, dtype=np.float64)
    if poses.ndim != 2 or poses.shape[1] != 9:
        raise ValueError(f"segment {segment.id}: poses must have shape (n, 9), got {poses.shape}")
    if not np.all(np.isfinite(poses)):
        raise ValueError(f"segment {segment.id}: poses hold NaN or infinity")
    source = {
        "file": str(segment.source_file),
        "first_frame": int(segment.first_frame),
        "last_frame": int(segment.last_frame),
    }
    if segment.fish is not None:
        source["fish"] = str(segment.fish)
    return {
        "id": int(segment.id),
        "label": segment.label,
        "source": source,
        "v_begin": _round(segment.v_begin, _SPEED_DECIMALS),
        "v_end": _round(segment.v_end, _SPEED_DECIMALS),
        "poses": _pose_rows(poses),
    }


def _encode(value, indent: str = "") -> str:
    """JSON text with one item per line, except that lists of numbers stay on one line.

    A pose row is nine numbers; keeping it on one line makes the file readable and ~9x shorter
    than ``json.dumps(indent=...)``.
    """
    inner = indent + "  "
    if isinstance(value, dict):
        items = [f"{inner}{json.dumps(k)}: {_encode(v, inner)}" for k, v in value.items()]
        return "{\n" + ",\n".join(items) + "\n" + indent + "}" if items else "{}"
    if isinstance(value, list):
        if all(isinstance(v, int | float) and not isinstance(v, bool) for v in value):
            return json.dumps(value, allow_nan=False)
        items = [inner + _encode(v, inner) for v in value]
        return "[\n" + ",\n".join(items) + "\n" + indent + "]" if items else "[]"
    return json.dumps(value, allow_nan=False)


def library_document(library: SegmentLibrary) -> dict:
    """The JSON document (plain dicts and lists) that :func:`write_library` writes."""
    doc = {
        "format": FORMAT,
        "version": VERSION,
        "fps": float(library.fps),
        "body_length_m": float(library.body_length_m),
        "speed_bins": [_round(v, _SPEED_DECIMALS) for v in np.asarray(library.speed_bins)],
        "segments": [_segment_document(s) for s in library.segments],
    }
    # Optional keys last, so libraries without them read exactly as before.
    if library.shape is not None:
        doc["shape"] = shape_document(library.shape)
    if library.provenance is not None:
        doc["provenance"] = dict(library.provenance)
    return doc


def write_library(path: os.PathLike | str, library: SegmentLibrary) -> None:
    """Write ``library`` to ``path`` as JSON, atomically (no half-written file on failure)."""
    text = _encode(library_document(library)) + "\n"
    with atomic_text(path) as f:
        f.write(text)


# --------------------------------------------------------------------------------------------
# reading


class _Reader:
    """Checks one parsed document; every failure names the file and the place in it."""

    def __init__(self, path: os.PathLike | str):
        self.path = path

    def fail(self, where: str, problem: str) -> AquariumError:
        place = f"{where}: " if where else ""
        return AquariumError(f"{self.path}: {place}{problem}")

    def key(self, obj: dict, name: str, where: str):
        if name not in obj:
            raise self.fail(where, f"missing key {name!r}")
        return obj[name]

    def mapping(self, value, where: str) -> dict:
        if not isinstance(value, dict):
            raise self.fail(where, f"expected an object, got {_kind(value)}")
        return value

    def number(self, value, where: str) -> float:
        if isinstance(value, bool) or not isinstance(value, int | float):
            raise self.fail(where, f"expected a number, got {_kind(value)}")
        if not math.isfinite(value):
            raise self.fail(where, f"is {value} (must be finite)")
        return float(value)

    def positive(self, value, where: str) -> float:
        number = self.number(value, where)
        if number <= 0:
            raise self.fail(where, f"must be positive, got {number}")
        return number

    def integer(self, value, where: str) -> int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise self.fail(where, f"expected a whole number, got {_kind(value)}")
        return value

    def text(self, value, where: str) -> str:
        if not isinstance(value, str) or not value:
            raise self.fail(where, f"expected a non-empty string, got {_kind(value)}")
        return value

    def speed_bins(self, value) -> np.ndarray:
        where = "speed_bins"
        if not isinstance(value, list) or len(value) < 2:
            raise self.fail(where, "expected a list of at least 2 bin edges (m/s)")
        edges = np.array([self.number(v, f"{where}[{i}]") for i, v in enumerate(value)])
        if np.any(np.diff(edges) <= 0):
            raise self.fail(where, "bin edges must be strictly increasing")
        return edges

    def poses(self, value, where: str) -> np.ndarray:
        if not isinstance(value, list) or len(value) < 2:
            raise self.fail(where, "expected a list of at least 2 pose rows")
        for r, row in enumerate(value):
            if not isinstance(row, list) or len(row) != 9:
                width = len(row) if isinstance(row, list) else _kind(row)
                raise self.fail(
                    f"{where}[{r}]",
                    f"expected 9 values (gx, gy, gz, ry_deg, rz_deg, a0_deg..a3_deg), got {width}",
                )
            for c, v in enumerate(row):
                self.number(v, f"{where}[{r}][{c}]")
        values = np.array(value, dtype=np.float64)
        first = values[0]
        if np.any(np.abs(first[POSITION]) > _ORIGIN_TOLERANCE_M) or (
            abs(first[RY]) > _ORIGIN_TOLERANCE_DEG
        ):
            raise self.fail(
                f"{where}[0]", "first pose is not at the origin (gx, gy, gz and ry_deg must be 0)"
            )
        return from_file_units(values)

    def segment(self, value, where: str) -> Segment:
        obj = self.mapping(value, where)
        label = self.key(obj, "label", where)
        if label not in LABELS:
            raise self.fail(f"{where}.label", f"{label!r} is not one of {', '.join(LABELS)}")
        source = self.mapping(self.key(obj, "source", where), f"{where}.source")
        first = self.integer(
            self.key(source, "first_frame", f"{where}.source"), f"{where}.source.first_frame"
        )
        last = self.integer(
            self.key(source, "last_frame", f"{where}.source"), f"{where}.source.last_frame"
        )
        if last <= first:
            raise self.fail(f"{where}.source", f"last_frame {last} must follow first_frame {first}")
        fish = source.get("fish")
        if fish is not None:
            fish = self.text(fish, f"{where}.source.fish")
        poses = self.poses(self.key(obj, "poses", where), f"{where}.poses")
        if len(poses) != last - first + 1:
            raise self.fail(
                f"{where}.poses",
                f"{len(poses)} rows, but frames {first}..{last} are {last - first + 1}",
            )
        speeds = []
        for name in ("v_begin", "v_end"):
            speed = self.number(self.key(obj, name, where), f"{where}.{name}")
            if speed < 0:
                raise self.fail(f"{where}.{name}", f"speed must not be negative, got {speed}")
            speeds.append(speed)
        return Segment(
            id=self.integer(self.key(obj, "id", where), f"{where}.id"),
            label=label,
            source_file=self.text(
                self.key(source, "file", f"{where}.source"), f"{where}.source.file"
            ),
            first_frame=first,
            last_frame=last,
            v_begin=speeds[0],
            v_end=speeds[1],
            poses=poses,
            fish=fish,
        )

    def library(self, doc) -> SegmentLibrary:
        doc = self.mapping(doc, "top level")
        fmt = self.key(doc, "format", "")
        if fmt != FORMAT:
            raise self.fail("format", f"expected {FORMAT!r}, got {fmt!r} (not a segment library)")
        version = self.key(doc, "version", "")
        if isinstance(version, bool) or version != VERSION:
            raise self.fail(
                "version", f"unsupported version {version!r} (this reader knows {VERSION})"
            )
        fps = self.positive(self.key(doc, "fps", ""), "fps")
        body_length = self.positive(self.key(doc, "body_length_m", ""), "body_length_m")
        bins = self.speed_bins(self.key(doc, "speed_bins", ""))
        items = self.key(doc, "segments", "")
        if not isinstance(items, list):
            raise self.fail("segments", f"expected a list, got {_kind(items)}")
        if not items:
            raise self.fail("segments", "the library holds no segment")
        segments = [self.segment(item, f"segments[{i}]") for i, item in enumerate(items)]
        seen: dict[int, int] = {}
        for i, segment in enumerate(segments):
            if segment.id in seen:
                raise self.fail(
                    f"segments[{i}].id",
                    f"id {segment.id} is also used by segments[{seen[segment.id]}]",
                )
            seen[segment.id] = i
        shape = None
        if "shape" in doc:
            shape = shape_from_document(doc["shape"], f"{self.path}: shape")
        provenance = None
        if "provenance" in doc:
            provenance = self.mapping(doc["provenance"], "provenance")
            for key, value in provenance.items():
                if isinstance(value, bool) or not isinstance(value, str | int | float):
                    raise self.fail(f"provenance.{key}", f"expected text or a number, got "
                                    f"{_kind(value)}")
        return SegmentLibrary(
            fps=fps, body_length_m=body_length, speed_bins=bins, segments=segments,
            shape=shape, provenance=provenance,
        )


def _kind(value) -> str:
    if value is None:
        return "null"
    if isinstance(value, bool):
        return "true/false"
    if isinstance(value, dict):
        return "an object"
    if isinstance(value, list):
        return "a list"
    if isinstance(value, str):
        return f"the string {value[:40]!r}"
    return type(value).__name__


def read_library(path: os.PathLike | str) -> SegmentLibrary:
    """Read and validate ``library.json``; any defect raises one-line :class:`AquariumError`."""
    doc = read_json(path)
    return _Reader(path).library(doc)

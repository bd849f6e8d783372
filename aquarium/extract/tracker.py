"""The extractor's driver: two videos and a calibration in, one fitted pose per frame out.

Per frame: predict the pose (constant velocity over the last two fitted frames), find the blob
nearest the prediction in each view (inside the tank's walls), fit (``fit``: least squares on
all free parameters; ``grid``: the paper's search), score it, and check it against the top
blob's skeleton read head first: a fit that strays from it, folds to a bend limit or points
the other way is refitted with the skeleton in the residuals. A fish that is lost (no blob,
two blobs, at the frame's edge) leaves a gap, never an invented pose; the next frame acquires
it afresh. A run that swims tail first for a body length is a head/tail flip: it is turned
round and refitted. Finally a short Savitzky–Golay smoother (cubic, so tail beats keep their
amplitude) runs over each run.
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import cv2
import numpy as np
import scipy.signal

from aquarium.body.net import BodyNet
from aquarium.body.shape import FishShape
from aquarium.body.silhouette import BodyOutline
from aquarium.body.skeleton import joint_positions
from aquarium.errors import AquariumError
from aquarium.extract import bodyfit, midline
from aquarium.extract.calibration import Calibration
from aquarium.extract.evaluation import ViewData, midline_gaps, residuals, score
from aquarium.extract.foreground import (
    Lost,
    Observation,
    find_fish,
    fish_is_dark,
    median_background,
    noise_threshold,
)
from aquarium.extract.grid import grid_search
from aquarium.extract.refine import (
    ALL,
    BEND_LIMIT,
    HORIZONTAL,
    RIGID,
    refine_pose,
    robust_cost,
)
from aquarium.extract.video import VideoReader
from aquarium.pose import A0, GY, RY, RZ, wrap_angle
from aquarium.views import OrthoView

BACKGROUND_SAMPLES = 25
ACQUIRE_FRAMES = 10  # no fish in this many first frames: the input is refused
MOTION_GAIN = 4  # a frame's blob motion times this votes for the head end (a few frames' worth)
# A fit whose joints lie further than this share of the body length from the top blob's
# skeleton is started again from the skeleton (see _Track.follow_skeleton).
STRAY_SHARE = 0.08
# A fit that overlaps the blobs this well (1 - IoU) is checked against the skeleton only every
# HEAD_CHECK_EVERY frames (a skeleton costs a few ms): on ground truth 99 % of the frames fit
# better; on the real larva, whose faint tail the model overlaps poorly, 1 % do.
CHECKED_SCORE = 0.25
HEAD_CHECK_EVERY = 4
BODY_STEP = 1 / 20  # of the body length: the spacing of the skeleton's points in the fit
# The blob is searched within this many body lengths of the predicted G: the fish reaches
# 0.96 L behind it (5/7 L to joint 7, then the caudal fin), and moves by a frame's swim. (At
# 0.9 the window cut the tail fin of about every other frame, and each such frame was searched
# again in the whole frame: 7 % of the time.)
SEARCH_REACH = 1.3
FLIP_WINDOW = 12  # frames over which a run's motion is checked for swimming tail first
FLIP_DISTANCE = 0.5  # body lengths moved tail first over the window that reveal a flip
SMOOTH_WINDOW, SMOOTH_ORDER = 5, 3
CONFIDENT_VOTE = 0.5  # a width vote this strong settles which end is the head
FLIP_TOLERANCE = 0.1  # a turned-round fit may score this much worse and still be taken
# ... and more so when the width vote asks for it: a body calibrated on a larva (big head,
# faint tail) overlaps nearly as well either way round.
HEAD_END_TOLERANCE = 0.3
WATER_MARGIN_PX = 3  # pixels beyond the calibrated walls where the fish may still show
CALIBRATION_PERCENTILE = 75  # of the calibration candidates' body lengths (calibration_pair)


@dataclass
class Extraction:
    """The result of :func:`extract_poses`.

    Attributes
    ----------
    frames : (N,) int64 video frame indices of the fitted frames (the first frame is 0).
    poses : (N, 9) float64 radians.
    scores : (N,) float64, ``1 - IoU`` of model and blob averaged over the views.
    lost : (M,) int64 frame indices where the fish was lost.
    shape : the calibrated body.
    fps : the videos' frame rate.
    top_only : True when no side view was given (gy at mid-height, rz = 0).
    method : "fit" or "grid".
    flips_corrected, reacquired : how often a head/tail flip was turned round and how often
        the track was acquired again after a loss or a poor fit.
    lost_reasons : reason -> number of frames.
    warnings : one-line warnings (e.g. the videos' frame counts differ).
    """

    frames: np.ndarray
    poses: np.ndarray
    scores: np.ndarray
    lost: np.ndarray
    shape: FishShape
    fps: float
    top_only: bool
    method: str
    flips_corrected: int = 0
    reacquired: int = 0
    lost_reasons: dict[str, int] = field(default_factory=dict)
    warnings: list[str] = field(default_factory=list)


def read_background(path: Path, size: tuple[int, int]) -> np.ndarray:
    """A background image as greyscale (h, w) uint8; wrong size or unreadable: one line."""
    if not Path(path).is_file():
        raise AquariumError(f"{path}: no such file")
    image = cv2.imread(str(path), cv2.IMREAD_GRAYSCALE)
    if image is None:
        raise AquariumError(f"{path}: not an image OpenCV can read")
    if (image.shape[1], image.shape[0]) != tuple(size):
        raise AquariumError(
            f"{path}: is {image.shape[1]}x{image.shape[0]}, the video is {size[0]}x{size[1]}"
        )
    return image


@dataclass
class _View:
    """One input video with its calibration, background and threshold."""

    name: str
    reader: VideoReader
    view: OrthoView
    background: np.ndarray | None = None
    threshold: int = 0
    dark: bool = True
    water: tuple[int, int, int, int] | None = None  # the tank's inside in this view's pixels

    def observe(self, frame, near=None, reach=None, area=None) -> Observation | Lost:
        return find_fish(frame, self.background, self.threshold, near, reach, area,
                         dark=self.dark, water=self.water)


def open_views(
    top: Path, side: Path | None, calibration: Calibration
) -> tuple[_View, _View | None, list[str]]:
    """The readers, checked against each other and the calibration."""
    warnings = []
    views = [_View("top", VideoReader(top), calibration.top)]
    if side is not None:
        if calibration.side is None:
            raise AquariumError(f"{side}: the calibration has no side view for it")
        views.append(_View("side", VideoReader(side), calibration.side))
    for v in views:
        v.water = water_region(v.view, calibration.tank)
    for v in views:
        if tuple(v.reader.size) != tuple(v.view.size):
            raise AquariumError(
                f"{v.reader.path}: is {v.reader.size[0]}x{v.reader.size[1]}, the calibration's "
                f"{v.name} view is {v.view.size[0]}x{v.view.size[1]}"
            )
    if len(views) == 2:
        a, b = views[0].reader, views[1].reader
        if abs(a.fps - b.fps) > 1e-3 * a.fps:
            raise AquariumError(
                f"{b.path}: runs at {b.fps:g} fps, {a.path} at {a.fps:g} fps (they must match)"
            )
        if a.n_frames != b.n_frames:
            warnings.append(
                f"{a.path} has {a.n_frames} frames, {b.path} {b.n_frames}: "
                f"using the first {min(a.n_frames, b.n_frames)}"
            )
    return views[0], (views[1] if len(views) == 2 else None), warnings


def water_region(view: OrthoView, tank) -> tuple[int, int, int, int]:
    """The tank's inside (x0, y0, x1, y1) in ``view``'s pixels, grown by
    :data:`WATER_MARGIN_PX` (walls read off a frame are good to a few pixels)."""
    corners = view.project(np.array([tank.lower, tank.upper]))
    low = np.floor(corners.min(axis=0)).astype(int) - WATER_MARGIN_PX
    high = np.ceil(corners.max(axis=0)).astype(int) + WATER_MARGIN_PX
    return int(low[0]), int(low[1]), int(high[0]), int(high[1])


class _Fitter:
    """Pose fitting for one calibrated body (the shape is set once, at acquisition)."""

    def __init__(self, top: _View, side: _View | None, method: str, tank_height: float):
        self.top, self.side, self.method = top, side, method
        self.free = ALL if side is not None else HORIZONTAL
        self.mid_height = tank_height / 2
        self.shape: FishShape | None = None
        self.outline: BodyOutline | None = None

    def set_shape(self, shape: FishShape) -> None:
        self.shape = shape
        self.outline = BodyOutline(BodyNet(shape))

    def refine_shape(self, pose: np.ndarray, views: list[ViewData]) -> None:
        """Width from the top view, height from the side, each the scale of the measured one
        whose outline best fits the blob at ``pose`` (9,) refitted for each candidate. (The
        length stays as measured: overlap scores prefer a body reaching into a side view's
        caudal fin, measured +10 % on ground truth.)"""
        ppm = self.top.view.pixels_per_metre

        def refit(outline: BodyOutline, length: float) -> np.ndarray:
            return refine_pose(outline, pose, views, length, self.free, ppm)

        for size, data in (("max_width", views[:1]), ("max_height", views[1:])):
            if not data:
                continue

            def cost(shape: FishShape, data=data) -> float:
                outline = self.outline.scaled(
                    shape.max_width / self.shape.max_width,
                    shape.max_height / self.shape.max_height,
                )
                fitted = refit(outline, shape.length)
                return float(robust_cost(residuals(outline, fitted[None], data, shape.length))[0])

            self.set_shape(bodyfit.refine_size(self.shape, size, cost))

    def calibrate_height(self, start: np.ndarray, views: list[ViewData]) -> None:
        """The height profile read off the side blob along the pose (9,) fitted from
        ``start``, where the fish shows its side (else the shape stays as it is): the default
        carp profile slides a zebrafish's pointed head backwards to fit it (on ground truth
        G 1 % L behind the truth)."""
        if len(views) < 2:
            return
        pose, _ = self.fit(start, views)
        obs = views[1].observation
        stations, heights = bodyfit.heights_along(
            obs.mask, obs.box, self.side.view, pose, self.shape.length
        )
        shape = bodyfit.calibrate_height(
            self.shape, stations, heights, self.side.view.pixels_per_metre
        )
        if shape is not None:
            self.set_shape(shape)

    @property
    def length_px(self) -> float:
        return self.shape.length * self.top.view.pixels_per_metre

    def views(
        self, obs_top: Observation, obs_side: Observation | None, body: np.ndarray | None = None
    ) -> list[ViewData]:
        """The views' data; ``body`` (P, 2) the top blob's skeleton along the body."""
        out = [ViewData(self.top.view, obs_top, body)]
        if obs_side is not None:
            out.append(ViewData(self.side.view, obs_side))
        return out

    def fit(self, start: np.ndarray, views: list[ViewData]) -> tuple[np.ndarray, float]:
        if self.side is None:
            start = start.copy()
            start[GY], start[RZ] = self.mid_height, 0.0
        if self.method == "grid":
            pose = grid_search(
                self.outline, start, views[0], views[1] if len(views) > 1 else None,
                self.shape.length,
            )
        elif len(views) > 1:
            # The top view fixes the body's shape, then both views place it: the side view
            # alone would fold the body to match a side blob shorter than the top's (a faint
            # tail), where it adds little to the bends a top view sees.
            ppm = self.top.view.pixels_per_metre
            pose = refine_pose(self.outline, start, views[:1], self.shape.length, HORIZONTAL, ppm)
            pose = refine_pose(self.outline, pose, views, self.shape.length, RIGID, ppm)
        else:
            pose = refine_pose(
                self.outline, start, views, self.shape.length, self.free,
                self.top.view.pixels_per_metre,
            )
        pose[RY] = wrap_angle(pose[RY])
        return pose, score(self.outline, pose, views, self.shape.length)

    def observe_pair(
        self, image_top: np.ndarray, image_side: np.ndarray | None, area: float | None = None
    ) -> tuple[Observation, Observation | None] | Lost:
        """The fish in the whole top frame and, when there is a side view, the side blob at
        its column (one fish); or why it is not there."""
        obs_top = self.top.observe(image_top, area=area)
        if isinstance(obs_top, Lost) or image_side is None:
            return obs_top if isinstance(obs_top, Lost) else (obs_top, None)
        matrix, offset = self.top.view.affine
        x = (obs_top.centroid[0] - offset[0]) / matrix[0, 0]
        near = self.side.view.project(np.array([x, self.mid_height, 0.0]))
        obs_side = self.side.observe(image_side, near)
        return obs_side if isinstance(obs_side, Lost) else (obs_top, obs_side)

    def calibrate(self, obs_top: Observation, obs_side: Observation | None) -> None:
        """The body (length, width profile, height; then refined by fitting) from one frame
        pair's blobs, the head at the top blob's wider end."""
        path, widths = self.midline_of(obs_top)
        if midline.head_vote(path, widths) < 0:
            path, widths = path[::-1], widths[::-1]
        side_thickness = None
        if obs_side is not None:
            side_thickness = bodyfit.column_thickness(obs_side.mask)
        self.set_shape(
            bodyfit.calibrate_shape(
                midline.arc_length(path), widths, self.top.view.pixels_per_metre,
                side_thickness, None if self.side is None else self.side.view.pixels_per_metre,
            )
        )
        views = self.views(obs_top, obs_side)
        start = self.candidates(path, self.side_height(obs_side))[0]
        self.refine_shape(start, views)
        self.calibrate_height(start, views)

    def midline_of(self, obs: Observation) -> tuple[np.ndarray, np.ndarray]:
        """The blob's skeleton path (M, 2) in frame pixels and its widths (M,)."""
        path = midline.skeleton_path(obs.mask)
        widths = midline.widths_along(obs.mask, path)
        return path + obs.box[:2], widths

    def body_part(self, path: np.ndarray) -> np.ndarray:
        """The head-first skeleton ``path`` (M, 2) pixels up to one body length from its
        head end, resampled every :data:`BODY_STEP` of the length (P, 2): behind the body
        the path runs on into the caudal fin's edge-on line, which the model does not
        reach."""
        arc = midline.arc_length(path)
        end = min(arc[-1], self.length_px)
        return midline.points_at(path, np.linspace(0.0, end, int(1 / BODY_STEP) + 1))

    def side_height(self, obs_side: Observation | None) -> float:
        """World y (m) of the side blob's centre, or mid-height without one."""
        if obs_side is None:
            return self.mid_height
        matrix, offset = self.side.view.affine
        return float((obs_side.centroid[1] - offset[1]) / matrix[1, 1])

    def candidates(self, path: np.ndarray, gy: float) -> list[np.ndarray]:
        """Both head-end readings of a skeleton path (head at its start first)."""
        world = midline.top_pixels_to_world(self.top.view, path)
        return [
            midline.pose_from_midline(world, self.shape.length, gy),
            midline.pose_from_midline(world[::-1], self.shape.length, gy),
        ]


AT_LIMIT = "no pose within the bend limits"


def at_bend_limit(pose: np.ndarray) -> bool:
    """Whether a fitted pose (9,) has a bend at :data:`BEND_LIMIT` (within 0.5°): the fit
    folded the model as far as it goes, so the blob is not this fish alone (a wall's shadow
    merged with it) or the body does not fit it; such a frame is lost, not recorded."""
    return bool(np.any(np.abs(pose[A0:]) >= BEND_LIMIT - np.radians(0.5)))


def flip_pose(pose: np.ndarray, length: float) -> np.ndarray:
    """The pose (9,) of the same midline read the other way round (snout at joint 7)."""
    joints = joint_positions(pose[None], length)[0]  # (6, 3)
    pose = midline.pose_from_midline(joints[::-1][:, [0, 2]], length, pose[GY], -pose[RZ])
    return pose


def _predict(history: list[np.ndarray]) -> np.ndarray:
    """Constant-velocity prediction (9,) of G, heading and pitch from the last two poses of a
    run (the last alone when it is the run's first). Bends start from the last frame's: a
    tail beat reverses within a few frames, and extrapolating it overshoots into the mirror
    image's basin (measured on beating test clips: bend RMSE 11° extrapolated, 7° held)."""
    prediction = history[-1].copy()
    if len(history) >= 2:
        step = history[-1][:A0] - history[-2][:A0]
        step[RY] = wrap_angle(step[RY])
        prediction[:A0] += step
    return prediction


def smooth_runs(frames: np.ndarray, poses: np.ndarray) -> np.ndarray:
    """Poses (N, 9) smoothed by a cubic Savitzky–Golay filter over each run of consecutive
    frames long enough for it; the heading is unwrapped first. A cubic over 5 frames passes a
    beat of 6 frames a period with most of its amplitude (a low-pass would flatten it)."""
    out = poses.copy()
    breaks = np.flatnonzero(np.diff(frames) != 1) + 1
    for run in np.split(np.arange(len(frames)), breaks):
        if len(run) < SMOOTH_WINDOW:
            continue
        values = poses[run].copy()
        values[:, RY] = np.unwrap(values[:, RY])
        values = scipy.signal.savgol_filter(values, SMOOTH_WINDOW, SMOOTH_ORDER, axis=0)
        values[:, RY] = wrap_angle(values[:, RY])
        out[run] = values
    return out


def extract_poses(
    top: Path,
    side: Path | None,
    calibration: Calibration,
    *,
    method: str = "fit",
    start: int = 0,
    frames: int | None = None,
    background_top: Path | None = None,
    background_side: Path | None = None,
    progress: Callable[[int], None] | None = None,
) -> Extraction:
    """Fit the body model to every frame of ``top`` (and ``side``) from frame ``start`` on,
    ``frames`` frames at most (all by default).

    ``progress`` is called with the number of frames done after each frame. Bad input (a
    missing or unreadable video, frame rates that differ, a calibration that does not fit the
    videos, no fish in the first frames) raises one-line :class:`AquariumError`.
    """
    if method not in ("fit", "grid"):
        raise AquariumError(f"--method: expected fit or grid, got {method!r}")
    top_view, side_view, warnings = open_views(top, side, calibration)
    views = [v for v in (top_view, side_view) if v is not None]
    total = min(v.reader.n_frames for v in views)
    if start >= total:
        raise AquariumError(f"--start {start}: the video has {total} frames")
    count = total - start if frames is None else min(frames, total - start)
    samples = []
    for v, given in zip(views, (background_top, background_side), strict=False):
        # From the whole video: over a short range a slow fish would stay in the median.
        samples.append(v.reader.sample(0, total, BACKGROUND_SAMPLES))
        if given is not None:
            v.background = read_background(given, v.reader.size)
        else:
            v.background = median_background(samples[-1])
    streams = [v.reader.frames(start, count) for v in views]
    fitter = _Fitter(top_view, side_view, method, calibration.tank.height)
    n = min(len(x) for x in samples)
    state = _Track(fitter, [(samples[0][k], samples[1][k] if side_view else None)
                            for k in range(n)])
    for i, pair in enumerate(zip(*streams, strict=False)):
        if i == 0:
            for v, frame in zip(views, pair, strict=False):
                v.threshold = noise_threshold(frame, v.background)
                v.dark = fish_is_dark(frame, v.background, v.threshold)
        state.step(start + i, pair[0], pair[1] if side_view else None)
        if progress is not None:
            progress(i + 1)
        if fitter.shape is None and i + 1 >= ACQUIRE_FRAMES:
            seen = ", ".join(f"{k} {n}" for k, n in state.reasons.items())
            raise AquariumError(
                f"{top}: no fish found in the first {ACQUIRE_FRAMES} frames from frame {start}"
                f" ({seen})"
            )
    if fitter.shape is None:
        raise AquariumError(f"{top}: no fish found from frame {start} on")
    fitted = np.array(state.frames, dtype=np.int64)
    poses = np.array(state.poses).reshape(-1, 9)
    if len(poses):
        poses = smooth_runs(fitted, poses)
        if side_view is None:
            poses[:, GY], poses[:, RZ] = fitter.mid_height, 0.0
    return Extraction(
        frames=fitted,
        poses=poses,
        scores=np.array(state.scores),
        lost=np.array(state.lost, dtype=np.int64),
        shape=fitter.shape,
        fps=top_view.reader.fps,
        top_only=side_view is None,
        method=method,
        flips_corrected=state.flips,
        reacquired=state.reacquired,
        lost_reasons=dict(state.reasons),
        warnings=warnings,
    )


class _Track:
    """The tracking state across frames: the current run, the record, the counters."""

    def __init__(self, fitter: _Fitter, samples: list[tuple[np.ndarray, np.ndarray | None]]):
        self.fitter = fitter
        self.samples = samples  # frame pairs spread over the video, to calibrate the body on
        self.frames: list[int] = []
        self.poses: list[np.ndarray] = []
        self.scores: list[float] = []
        self.lost: list[int] = []
        self.reasons: Counter = Counter()
        self.run: list[np.ndarray] = []  # poses of the current run
        self.flips = 0
        self.reacquired = 0
        self.previous_top: Observation | None = None  # the last frame's blob (motion vote)
        self.last_heading: tuple[int, float] | None = None  # (frame, ry) of the last fit

    def lose(self, frame: int, reason: str) -> None:
        self.lost.append(frame)
        self.reasons[reason] += 1
        self.run = []
        self.previous_top = None  # a motion vote needs the blob of the frame just before

    def step(self, frame: int, image_top: np.ndarray, image_side: np.ndarray | None) -> None:
        fitter = self.fitter
        if not self.run:
            self.acquire(frame, image_top, image_side)
            return
        prediction = _predict(self.run)
        reach = SEARCH_REACH * fitter.length_px
        area = self.expected_area
        near_top = fitter.top.view.project(prediction[:3])
        obs_top = fitter.top.observe(image_top, near_top, reach, area)
        obs_side = None
        if image_side is not None:
            near_side = fitter.side.view.project(prediction[:3])
            obs_side = fitter.side.observe(image_side, near_side, reach)
        for obs in (obs_top, obs_side):
            if isinstance(obs, Lost):
                self.lose(frame, obs.reason)
                return
        pose, quality = fitter.fit(prediction, fitter.views(obs_top, obs_side))
        if (quality > CHECKED_SCORE or at_bend_limit(pose)
                or len(self.run) % HEAD_CHECK_EVERY == 0):
            path, widths = fitter.midline_of(obs_top)
            reading = self.reading(path, widths, obs_side, prediction)
            if reading is not None:
                pose, quality = self.follow_skeleton(reading, obs_top, obs_side, prediction,
                                                     pose, quality)
        views = fitter.views(obs_top, obs_side)
        if at_bend_limit(pose):
            self.lose(frame, AT_LIMIT)
            return
        self.record(frame, pose, quality, obs_top)
        self.check_flip(views)

    def reading(self, path, widths, obs_side, prediction):
        """The top blob's skeleton ``path`` (M, 2) frame pixels read head first: ``(pose (9,)
        on it, the body's part of it (P, 2) head first)``, or None without a skeleton. The
        head is the wider end when the width vote is confident (on the real larva it names
        DeepLabCut's head end on 240 of 243 frames), else the end that keeps the
        ``prediction``'s (9,) heading."""
        if len(path) < 3:
            return None
        vote = midline.head_vote(path, widths)
        head_first, tail_first = self.fitter.candidates(path, self.fitter.side_height(obs_side))
        if abs(vote) < CONFIDENT_VOTE:
            vote = np.cos(head_first[RY] - prediction[RY])
        pose, path = (head_first, path) if vote >= 0 else (tail_first, path[::-1])
        return pose, self.fitter.body_part(path)

    def follow_skeleton(self, reading, obs_top, obs_side, prediction, pose, quality):
        """The fit ``pose`` (9,) from the ``prediction`` (9,) checked against the top blob's
        skeleton ``reading`` (see :meth:`reading`). Where it strays from the skeleton (a fit
        stuck in a fold, its tail folded back along the head, or slid along the blob), points
        its snout the other way, or folds to the bend limit, the fit is done again with the
        skeleton in the residuals, from the prediction and from the reading, and the better
        of the two is kept (a turned-round reading may score a little worse,
        :data:`HEAD_END_TOLERANCE`: a body calibrated on a larva, big head and faint tail,
        overlaps nearly as well either way round). On clean video the first fit follows the
        skeleton and costs nothing more."""
        start, body = reading
        turned = np.cos(start[RY] - pose[RY]) < 0
        if not turned and self.strays(pose, body) <= STRAY_SHARE and not at_bend_limit(pose):
            return pose, quality
        views = self.fitter.views(obs_top, obs_side, body)
        kept, kept_quality = self.fitter.fit(prediction, views)
        fitted, fitted_quality = self.fitter.fit(start, views)
        if fitted_quality > kept_quality + (HEAD_END_TOLERANCE if turned else 0.0):
            return kept, kept_quality
        if turned:
            self.flips += 1
            self.run = self.run[-1:]  # the velocity of the wrong reading must not carry over
        else:
            self.reacquired += 1
        return fitted, fitted_quality

    def strays(self, pose: np.ndarray, body: np.ndarray) -> float:
        """How far (share of the body length) the centre line of ``pose`` (9,) and the top
        blob's skeleton along the body ``body`` (P, 2) frame pixels lie from each other, at
        worst (either way: a tail folded back along the head lies on the skeleton, but leaves
        the skeleton's tail uncovered)."""
        fitter = self.fitter
        sections = fitter.outline.sections(pose[None], np.array([fitter.shape.length]))
        matrix, offset = fitter.top.view.affine
        gaps = midline_gaps(sections[..., 0, :] @ matrix.T + offset, body)
        return float(gaps.max() / fitter.length_px)

    @property
    def expected_area(self) -> float:
        shape = self.fitter.shape
        ppm = self.fitter.top.view.pixels_per_metre
        return 0.6 * shape.length * shape.max_width * ppm**2  # a profile fills ~60 % of L × W

    def best_restart(self, obs_top, obs_side, views, pose, quality):
        """A fit from the blob's skeleton read with the current heading; the better of it and
        ``pose``."""
        path, _ = self.fitter.midline_of(obs_top)
        if len(path) < 3:
            return pose, quality
        gy = self.fitter.side_height(obs_side)
        best = (pose, quality)
        for candidate in self.fitter.candidates(path, gy):
            if np.cos(candidate[RY] - pose[RY]) < 0:
                continue  # a restart keeps the heading; turning round is check_flip's call
            fitted = self.fitter.fit(candidate, views)
            if fitted[1] < best[1]:
                best = fitted
        if best[1] < quality:
            self.reacquired += 1
        return best

    def acquire(self, frame: int, image_top, image_side) -> None:
        """Find the fish in the whole frame and start a run (calibrating the body the first
        time)."""
        fitter = self.fitter
        area = None if fitter.shape is None else self.expected_area
        found = fitter.observe_pair(image_top, image_side, area)
        if isinstance(found, Lost):
            self.lose(frame, found.reason)
            return
        obs_top, obs_side = found
        path, widths = fitter.midline_of(obs_top)
        if len(path) < 3:
            self.lose(frame, "no fish")
            return
        vote = midline.head_vote(path, widths, self.motion(obs_top))
        if fitter.shape is None:
            fitter.calibrate(*self.calibration_pair(found))
        else:
            self.reacquired += 1
        head_first, tail_first = fitter.candidates(path, fitter.side_height(obs_side))
        if (
            abs(vote) < CONFIDENT_VOTE
            and self.last_heading is not None
            and frame - self.last_heading[0] <= FLIP_WINDOW
        ):
            # A short loss: the heading continues (a fish does not turn round in a blink).
            turn = abs(wrap_angle(head_first[RY] - self.last_heading[1]))
            vote += 2.0 * (np.cos(turn) if np.isfinite(turn) else 0.0)
        start, path = (head_first, path) if vote >= 0 else (tail_first, path[::-1])
        views = fitter.views(obs_top, obs_side, fitter.body_part(path))
        pose, quality = fitter.fit(start, views)
        if at_bend_limit(pose):
            self.lose(frame, AT_LIMIT)
            return
        self.record(frame, pose, quality, obs_top)

    def calibration_pair(self, current: tuple[Observation, Observation | None]):
        """The blobs (top, side) to calibrate the body on (paper 3.2.3: a nearly straight
        frame), of the sampled frames and the current one: of those no larger than the
        median (a blob merged with a wall's shadow is larger) the straighter half, and of
        these the one whose body length is nearest their upper quartile (pitch, which
        foreshortens a top view, and a faint tail only ever shorten a blob; a skeleton that
        strays into a fin lengthens one now and then), preferring a confident head vote. On
        ground truth the first frame, pitched, calibrated a body 2 % short; on the real larva,
        often against a wall, the first frame merged with the wall."""
        found = [current]
        for image_top, image_side in self.samples:
            pair = self.fitter.observe_pair(image_top, image_side)
            if not isinstance(pair, Lost):
                found.append(pair)
        rows = []
        for pair in found:
            path, widths = self.fitter.midline_of(pair[0])
            if len(path) < 3:
                continue
            arc = midline.arc_length(path)
            straight = np.linalg.norm(path[-1] - path[0]) / max(arc[-1], 1e-9)
            vote = midline.head_vote(path, widths)
            if vote < 0:
                arc, widths = arc[-1] - arc[::-1], widths[::-1]
            length = bodyfit.body_length_px(arc, widths)
            rows.append((length, pair[0].area, straight, abs(vote) >= CONFIDENT_VOTE, pair))
        if not rows:
            return current
        small = [r for r in rows if r[1] <= np.median([r[1] for r in rows])]
        straight = [r for r in small if r[2] >= np.median([r[2] for r in small])]
        length = float(np.percentile([r[0] for r in straight], CALIBRATION_PERCENTILE))
        return min(straight, key=lambda r: (not r[3], abs(r[0] - length)))[4]

    def motion(self, obs_top: Observation) -> np.ndarray | None:
        """The blob's displacement (2,) pixels since the previous frame, if there was one."""
        if self.previous_top is None:
            return None
        return (obs_top.centroid - self.previous_top.centroid) * MOTION_GAIN

    def record(self, frame: int, pose: np.ndarray, quality: float, obs_top) -> None:
        self.frames.append(frame)
        self.poses.append(pose)
        self.scores.append(quality)
        self.run.append(pose)
        self.previous_top = obs_top
        self.last_heading = (frame, float(pose[RY]))

    def check_flip(self, views: list[ViewData]) -> None:
        """Turn the run round when its fish has been swimming tail first (fish swim head
        first): refit the current frame flipped and re-read the run's earlier poses."""
        run = self.run
        if len(run) < FLIP_WINDOW:
            return
        first, last = run[-FLIP_WINDOW], run[-1]
        heading = np.array([np.cos(last[RY]), -np.sin(last[RY])])  # (x, z) facing direction
        moved = np.dot((last - first)[[0, 2]], heading)
        if moved > -FLIP_DISTANCE * self.fitter.shape.length:
            return
        length = self.fitter.shape.length
        flipped, quality = self.fitter.fit(flip_pose(last, length), views)
        if quality > self.scores[-1] + FLIP_TOLERANCE:
            return
        self.flips += 1
        n = len(run)
        for k in range(1, n):
            self.poses[-1 - k] = flip_pose(self.poses[-1 - k], length)
        self.poses[-1], self.scores[-1] = flipped, quality
        self.run = self.poses[-n:]
        self.last_heading = (self.frames[-1], float(flipped[RY]))

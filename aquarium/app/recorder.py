"""Recording the view: MP4 video encoded off the render thread, and PNG screenshots.

:class:`VideoRecorder` keeps the frame's own cost to a read into GPU memory. ``capture``
asks GL to copy the framebuffer into one of a small ring of ``ctx.buffer`` s (a pixel pack
buffer: on a GPU the copy runs without stalling the frame); the buffer is read out on the next
``capture``, one frame later, when the copy is done, into a reused host array that goes to
a writer thread that
flips the rows (GL's are bottom-up), drops alpha and feeds
:func:`aquarium.media.video_writer` (H.264, written to a temporary file that is
renamed into place when the video is complete). Only host arrays cross threads: every GL call
stays on the thread that owns the context.

:meth:`VideoRecorder.frame_due` says whether the clock the caller goes by (wall or simulation
time) has reached the next video frame: capturing only then, a window drawing 60 or 300
frames a second still gives a video that plays in real time, and the encoder (libx264's
``veryfast`` preset) has less to do.

Frames are never dropped. What may wait for the encoder is bounded (``queue_frames``); when
the encoder falls behind, ``capture`` waits for it, so the video holds every captured frame at
its rate and the window slows down instead. Those waits are counted (``stalls``,
``stall_seconds``) for the panel to report.
"""

from __future__ import annotations

import atexit
import collections
import datetime as dt
import os
import queue
import sys
import threading
import time
from collections.abc import Callable
from pathlib import Path

import cv2
import moderngl
import numpy as np

from aquarium.errors import AquariumError
from aquarium.fileio import check_writable
from aquarium.media import video_writer, write_png

_STOP = object()  # tells the writer thread that no more frames come
_POLL_S = 0.1  # how often a waiting capture checks that the writer is still alive
LIVE_PRESET = "veryfast"  # libx264: fast enough to keep up with 720p at 30 fps beside the app


class VideoRecorder:
    """Records frames of ``size`` into an MP4 at ``path``, from the GL thread.

    Parameters
    ----------
    ctx : the GL context the frames are drawn in (its thread calls ``capture`` and ``stop``).
    size : (width, height) pixels of the video. A framebuffer of another size (the window was
        resized while recording) is scaled to fit inside it, centred on black.
    path : the .mp4 to write; it appears only when :meth:`stop` has completed it.
    fps : the video's frame rate.
    ring : pixel buffers in the GL ring (2 is enough for a one-frame delay).
    queue_frames : frames that may wait for the encoder, each a reused
        (height, width, 4) uint8 array.
    prefer_h264 : H.264 when imageio-ffmpeg is available, else MPEG-4 part 2.
    preset : libx264's speed preset.
    """

    def __init__(
        self,
        ctx: moderngl.Context,
        size: tuple[int, int],
        path: str | os.PathLike,
        fps: float,
        *,
        ring: int = 2,
        queue_frames: int = 8,
        prefer_h264: bool = True,
        preset: str = LIVE_PRESET,
    ):
        width, height = int(size[0]), int(size[1])
        if width <= 0 or height <= 0:
            raise ValueError(f"video size must be positive, got {size}")
        if fps <= 0:
            raise ValueError(f"video frame rate must be positive, got {fps}")
        self.path = check_writable(path)
        self.ctx = ctx
        self.size = (width, height)
        self.fps = float(fps)
        self.frames_captured = 0
        self.frames_written = 0
        self.stalls = 0
        self.stall_seconds = 0.0
        self.codec: str | None = None
        self._free = [ctx.buffer(reserve=width * height * 4) for _ in range(max(2, ring))]
        # Buffers holding a frame (and its size) that GL may still be copying.
        self._in_flight: collections.deque[tuple[moderngl.Buffer, tuple[int, int]]] = (
            collections.deque())
        # Host copies go round: main thread fills one from a GL buffer, the writer encodes it
        # and hands it back. Reusing them spares a 4-bytes-a-pixel allocation every frame, and
        # their number bounds what may wait for the encoder.
        self._spare: queue.Queue[np.ndarray] = queue.Queue()
        for _ in range(max(1, queue_frames)):
            self._spare.put(np.empty((height, width, 4), dtype=np.uint8))
        self._filled: queue.Queue = queue.Queue()
        self._error: BaseException | None = None
        self._stopped = False
        self._thread = threading.Thread(
            target=self._write_all, args=(prefer_h264, preset), name="video-writer", daemon=True
        )
        self._thread.start()
        # A daemon thread, so a forgotten recorder cannot hang the interpreter's exit; at exit
        # the recording is still stopped, so the file is complete.
        atexit.register(self._stop_at_exit)

    @property
    def recording(self) -> bool:
        """Whether frames are being taken (until :meth:`stop`)."""
        return not self._stopped

    @property
    def frames_pending(self) -> int:
        """Frames captured but not yet written."""
        return self.frames_captured - self.frames_written

    def frame_due(self, seconds: float) -> bool:
        """Whether a frame at ``seconds`` since the recording began (on the caller's clock)
        is the next frame of the video: the video's frame k shows time k / fps."""
        return seconds * self.fps >= self.frames_captured

    def capture(self, framebuffer: moderngl.Framebuffer) -> None:
        """Take this frame of ``framebuffer`` (colour attachment 0, single-sampled). The
        previous frame's pixels are handed to the writer now."""
        if self._stopped:
            raise RuntimeError("capture after stop")
        self._raise_writer_error()
        while self._in_flight:  # last frame's copy is done by now: hand it over first
            self._hand_over(*self._in_flight.popleft())
        size = (int(framebuffer.size[0]), int(framebuffer.size[1]))
        buffer = self._free.pop()
        if buffer.size < size[0] * size[1] * 4:
            buffer.orphan(size[0] * size[1] * 4)  # a larger window: a larger store
        framebuffer.read_into(buffer, viewport=(0, 0, *size), components=4, alignment=1)
        self._in_flight.append((buffer, size))
        self.frames_captured += 1

    def stop(self) -> Path:
        """Hand over the last frame, wait for the writer to complete the file, and return
        its path. Safe to call again (returns the same path) and from ``finally`` blocks;
        call it before the GL context is released."""
        if not self._stopped:
            self._stopped = True
            try:
                while self._in_flight:
                    self._hand_over(*self._in_flight.popleft())
            finally:
                self._finish_writer()
                atexit.unregister(self._stop_at_exit)
                for buffer in (*self._free, *(b for b, _ in self._in_flight)):
                    buffer.release()
                self._free.clear()
                self._in_flight.clear()
        self._raise_writer_error()
        return self.path

    # -- main thread -----------------------------------------------------------------------

    def _hand_over(self, buffer: moderngl.Buffer, size: tuple[int, int]) -> None:
        pixels = self._take_spare()
        if pixels.shape[:2] != (size[1], size[0]):
            pixels = np.empty((size[1], size[0], 4), dtype=np.uint8)  # replaces the spare
        buffer.read_into(pixels, size=pixels.nbytes)
        self._free.append(buffer)
        self._filled.put(pixels)

    def _take_spare(self) -> np.ndarray:
        """A free host array; waits (a stall) while all of them wait for the encoder."""
        try:
            return self._spare.get_nowait()
        except queue.Empty:
            pass
        self.stalls += 1
        start = time.perf_counter()
        try:
            while True:
                self._raise_writer_error()
                try:
                    return self._spare.get(timeout=_POLL_S)
                except queue.Empty:
                    continue
        finally:
            self.stall_seconds += time.perf_counter() - start

    def _stop_at_exit(self) -> None:
        """:meth:`stop` for an interpreter that exits without it. The GL context may be gone
        by then, so the last frame (still in GL memory) may be lost; the file is completed
        with the frames already read, and any failure is told on stderr (nobody is left to
        catch it)."""
        try:
            self.stop()
        except Exception as err:  # at exit there is no caller to raise to
            self._finish_writer()
            print(f"{self.path}: recording stopped at exit: {err}", file=sys.stderr)

    def _finish_writer(self) -> None:
        if self._thread.is_alive():
            self._filled.put(_STOP)
            self._thread.join()

    def _raise_writer_error(self) -> None:
        if self._error is not None:
            error = self._error
            if isinstance(error, AquariumError):
                raise AquariumError(str(error)) from None
            raise RuntimeError(f"{self.path}: the video writer failed: {error}") from error

    # -- writer thread ---------------------------------------------------------------------

    def _write_all(self, prefer_h264: bool, preset: str) -> None:
        try:
            with video_writer(self.path, self.size, self.fps, prefer_h264=prefer_h264,
                              preset=preset) as out:
                self.codec = out.codec
                while (pixels := self._filled.get()) is not _STOP:
                    rgb = pixels[::-1, :, :3]  # rows top first; the writer copies once
                    out.write(rgb if rgb.shape[:2] == self.size[::-1] else
                              fit_inside(rgb, self.size))
                    self.frames_written += 1
                    self._spare.put(pixels)
        except BaseException as err:  # handed to the GL thread, which raises it
            self._error = err


def fit_inside(rgb: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    """``rgb`` (H, W, 3) uint8 scaled, aspect kept, to fit inside ``size`` (width, height)
    and centred on black: a (height, width, 3) uint8 frame."""
    width, height = size
    scale = min(width / rgb.shape[1], height / rgb.shape[0])
    w = min(width, max(1, round(rgb.shape[1] * scale)))
    h = min(height, max(1, round(rgb.shape[0] * scale)))
    frame = np.zeros((height, width, 3), dtype=np.uint8)
    top, left = (height - h) // 2, (width - w) // 2
    interpolation = cv2.INTER_AREA if scale < 1 else cv2.INTER_LINEAR
    frame[top:top + h, left:left + w] = cv2.resize(rgb, (w, h), interpolation=interpolation)
    return frame


def screenshot_name(now: dt.datetime) -> str:
    """``aquarium-YYYYmmdd-HHMMSS-fff.png`` for the moment ``now`` (fff: milliseconds)."""
    return f"aquarium-{now:%Y%m%d-%H%M%S}-{now.microsecond // 1000:03d}.png"


def read_framebuffer_rgb(framebuffer: moderngl.Framebuffer,
                         size: tuple[int, int] | None = None) -> np.ndarray:
    """(height, width, 3) uint8 of colour attachment 0, top row first; ``size`` defaults to
    the framebuffer's."""
    width, height = size if size is not None else framebuffer.size
    raw = framebuffer.read(viewport=(0, 0, width, height), components=3, alignment=1)
    return np.frombuffer(raw, dtype=np.uint8).reshape(height, width, 3)[::-1]


def write_screenshot(
    framebuffer: moderngl.Framebuffer,
    directory: str | os.PathLike,
    *,
    size: tuple[int, int] | None = None,
    clock: Callable[[], dt.datetime] = dt.datetime.now,
) -> Path:
    """Write colour attachment 0 of ``framebuffer`` as a PNG named by :func:`screenshot_name`
    in ``directory`` and return its path.

    An existing file is never replaced: when the name is taken (two shots in one millisecond,
    or a file already there), ``-1``, ``-2``, … is added before the suffix. ``clock`` gives
    the time (injectable for tests); ``size`` defaults to the framebuffer's.
    """
    folder = Path(directory)
    if not folder.is_dir():
        raise AquariumError(f"{folder}: screenshot folder does not exist")
    rgb = read_framebuffer_rgb(framebuffer, size)
    stem = screenshot_name(clock()).removesuffix(".png")
    for attempt in range(1000):
        path = folder / (f"{stem}.png" if attempt == 0 else f"{stem}-{attempt}.png")
        try:
            write_png(path, rgb, overwrite=False)
        except FileExistsError:
            continue
        return path
    raise AquariumError(f"{folder}: no free screenshot name for {stem}.png")

"""Recording the view: MP4 video encoded off the render thread, and PNG screenshots.

:class:`VideoRecorder` keeps the frame's own cost to a read into GPU memory. ``capture``
asks GL to copy the framebuffer into one of a small ring of ``ctx.buffer`` s (a pixel pack
buffer: on a GPU the copy runs without stalling the frame); the buffer is read out on the next
``capture``, one frame later, when the copy is done, and its bytes go to a writer thread that
flips the rows (GL's are bottom-up), drops alpha and feeds
:func:`aquarium.media.video_writer` (H.264, written to a temporary file that is
renamed into place when the video is complete). Only bytes cross threads: every GL call stays
on the thread that owns the context.

Frames are never dropped. The queue to the writer is bounded (``queue_frames``); when the
encoder falls behind, ``capture`` waits for it, so the video holds every captured frame at
its rate and the window slows down instead. Those waits are counted (``stalls``,
``stall_seconds``) for the panel to report.
"""

from __future__ import annotations

import atexit
import collections
import datetime as dt
import os
import queue
import threading
import time
from collections.abc import Callable
from pathlib import Path

import moderngl
import numpy as np

from aquarium.errors import AquariumError
from aquarium.fileio import check_writable
from aquarium.media import video_writer, write_png

_STOP = object()  # tells the writer thread that no more frames come
_POLL_S = 0.1  # how often a waiting capture checks that the writer is still alive


class VideoRecorder:
    """Records frames of ``size`` into an MP4 at ``path``, from the GL thread.

    Parameters
    ----------
    ctx : the GL context the frames are drawn in (its thread calls ``capture`` and ``stop``).
    size : (width, height) pixels of every captured framebuffer.
    path : the .mp4 to write; it appears only when :meth:`stop` has completed it.
    fps : the video's frame rate.
    ring : pixel buffers in the GL ring (2 is enough for a one-frame delay).
    queue_frames : frames (4 bytes a pixel each) that may wait for the encoder.
    prefer_h264 : H.264 when imageio-ffmpeg is available, else MPEG-4 part 2.
    """

    def __init__(
        self,
        ctx: moderngl.Context,
        size: tuple[int, int],
        path: str | os.PathLike,
        fps: float,
        *,
        ring: int = 3,
        queue_frames: int = 8,
        prefer_h264: bool = True,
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
        self._frame_bytes = width * height * 4
        self._free = [ctx.buffer(reserve=self._frame_bytes) for _ in range(max(2, ring))]
        self._in_flight: collections.deque[moderngl.Buffer] = collections.deque()
        self._queue: queue.Queue = queue.Queue(maxsize=max(1, queue_frames))
        self._error: BaseException | None = None
        self._stopped = False
        self._thread = threading.Thread(
            target=self._write_all, args=(prefer_h264,), name="video-writer", daemon=True
        )
        self._thread.start()
        # A daemon thread, so a forgotten recorder cannot hang the interpreter's exit; at exit
        # it is still given the frames it has and finishes the file.
        atexit.register(self._finish_writer)

    @property
    def recording(self) -> bool:
        """Whether frames are being taken (until :meth:`stop`)."""
        return not self._stopped

    @property
    def frames_pending(self) -> int:
        """Frames captured but not yet written."""
        return self.frames_captured - self.frames_written

    def capture(self, framebuffer: moderngl.Framebuffer) -> None:
        """Take this frame of ``framebuffer`` (colour attachment 0, single-sampled, of
        :attr:`size`). The previous frame's pixels are handed to the writer now."""
        if self._stopped:
            raise RuntimeError("capture after stop")
        self._raise_writer_error()
        if tuple(framebuffer.size) != self.size:
            raise ValueError(f"framebuffer is {framebuffer.size[0]}x{framebuffer.size[1]}, "
                             f"the video {self.size[0]}x{self.size[1]}")
        while self._in_flight:  # read last frame's copy (done by now) before queuing this one
            self._hand_over(self._in_flight.popleft())
        buffer = self._free.pop()
        framebuffer.read_into(buffer, viewport=(0, 0, *self.size), components=4, alignment=1)
        self._in_flight.append(buffer)
        self.frames_captured += 1

    def stop(self) -> Path:
        """Hand over the last frame, wait for the writer to complete the file, and return
        its path. Safe to call again (returns the same path) and from ``finally`` blocks;
        call it before the GL context is released."""
        if not self._stopped:
            self._stopped = True
            try:
                while self._in_flight:
                    self._hand_over(self._in_flight.popleft())
            finally:
                self._finish_writer()
                atexit.unregister(self._finish_writer)
                for buffer in self._free:
                    buffer.release()
                self._free.clear()
        self._raise_writer_error()
        return self.path

    # -- main thread -----------------------------------------------------------------------

    def _hand_over(self, buffer: moderngl.Buffer) -> None:
        data = buffer.read()
        self._free.append(buffer)
        self._put(data)

    def _put(self, item) -> None:
        try:
            self._queue.put_nowait(item)
            return
        except queue.Full:
            pass
        self.stalls += 1
        start = time.perf_counter()
        try:
            while True:
                self._raise_writer_error()
                try:
                    self._queue.put(item, timeout=_POLL_S)
                    return
                except queue.Full:
                    continue
        finally:
            self.stall_seconds += time.perf_counter() - start

    def _finish_writer(self) -> None:
        if self._thread.is_alive():
            if self._error is None:
                self._put(_STOP)
            self._thread.join()

    def _raise_writer_error(self) -> None:
        if self._error is not None:
            error = self._error
            if isinstance(error, AquariumError):
                raise AquariumError(str(error)) from None
            raise RuntimeError(f"{self.path}: the video writer failed: {error}") from error

    # -- writer thread ---------------------------------------------------------------------

    def _write_all(self, prefer_h264: bool) -> None:
        width, height = self.size
        try:
            with video_writer(self.path, self.size, self.fps, prefer_h264=prefer_h264) as out:
                self.codec = out.codec
                while (item := self._queue.get()) is not _STOP:
                    rgba = np.frombuffer(item, dtype=np.uint8).reshape(height, width, 4)
                    out.write(rgba[::-1, :, :3])  # rows top first; the writer copies once
                    self.frames_written += 1
        except BaseException as err:  # handed to the GL thread, which raises it
            self._error = err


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

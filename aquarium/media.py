"""Writing image and video files: PNG screenshots and MP4 videos, atomically (no GL here, so the
renderer and the extractor share it).

PNG goes through OpenCV (its PNG encoder is deterministic: the same pixels give the same
bytes). MP4 is H.264 through the ffmpeg that imageio-ffmpeg carries where it is available,
else MPEG-4 part 2 (``mp4v``) through OpenCV, whose bundled FFmpeg has no H.264 encoder
(docs/GL-NOTES.md). Either way frames go to a temporary file beside the target, renamed into place
only when the video is complete.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Iterator
from pathlib import Path

import cv2
import numpy as np

from aquarium.errors import AquariumError
from aquarium.fileio import atomic_path


def write_png(path: str | os.PathLike, rgb: np.ndarray, *, overwrite: bool = True) -> None:
    """Write ``rgb`` (H, W, 3) uint8, top row first, as a PNG at ``path`` (atomically).

    With ``overwrite=False`` an existing file is never replaced (:class:`FileExistsError`).
    """
    rgb = np.asarray(rgb)
    if rgb.dtype != np.uint8 or rgb.ndim != 3 or rgb.shape[2] != 3:
        raise ValueError(f"expected an (H, W, 3) uint8 image, got {rgb.shape} {rgb.dtype}")
    with atomic_path(path, overwrite=overwrite) as tmp:
        ok, encoded = cv2.imencode(".png", np.ascontiguousarray(rgb[..., ::-1]))
        if not ok:
            raise AquariumError(f"{path}: the PNG encoder failed")
        tmp.write_bytes(encoded.tobytes())


def h264_available() -> bool:
    """Whether imageio-ffmpeg (and so libx264) can be used."""
    try:
        import imageio_ffmpeg

        imageio_ffmpeg.get_ffmpeg_exe()
    except (ImportError, RuntimeError):
        return False
    return True


class _FfmpegH264:
    """Frames piped to ffmpeg's libx264. Bit-exact flags and no metadata, so the same frames
    give the same bytes."""

    codec = "h264"

    def __init__(self, path: Path, size: tuple[int, int], fps: float, preset: str):
        import imageio_ffmpeg

        w, h = size
        # 4:2:0 needs even sizes; odd-sized videos keep full chroma instead of being cropped.
        pix_fmt = "yuv420p" if w % 2 == 0 and h % 2 == 0 else "yuv444p"
        self._writer = imageio_ffmpeg.write_frames(
            str(path),
            size,
            fps=fps,
            codec="libx264",
            pix_fmt_in="rgb24",
            pix_fmt_out=pix_fmt,
            quality=None,
            bitrate=None,
            macro_block_size=1,
            ffmpeg_log_level="error",
            output_params=["-crf", "18", "-preset", preset, "-map_metadata", "-1",
                           "-fflags", "+bitexact", "-flags:v", "+bitexact", "-f", "mp4"],
        )
        self._writer.send(None)

    def write(self, rgb: np.ndarray) -> None:
        self._writer.send(np.ascontiguousarray(rgb))

    def close(self) -> None:
        self._writer.close()


class _OpenCvMpeg4:
    """Frames through OpenCV's bundled FFmpeg as MPEG-4 part 2 in MP4."""

    codec = "mp4v"

    def __init__(self, path: Path, size: tuple[int, int], fps: float, preset: str):
        self._writer = cv2.VideoWriter(str(path), cv2.VideoWriter_fourcc(*"mp4v"), fps, size)
        if not self._writer.isOpened():
            raise AquariumError(f"{path}: OpenCV cannot open an mp4v video for writing")

    def write(self, rgb: np.ndarray) -> None:
        self._writer.write(np.ascontiguousarray(rgb[..., ::-1]))

    def close(self) -> None:
        self._writer.release()


@contextlib.contextmanager
def video_writer(
    path: str | os.PathLike,
    size: tuple[int, int],
    fps: float,
    *,
    prefer_h264: bool = True,
    preset: str = "fast",
) -> Iterator:
    """Open an MP4 at ``path`` for frames of ``size`` (width, height) at ``fps``.

    Yields an object with ``write(rgb (H, W, 3) uint8)`` and ``codec``. The file appears at
    ``path`` only if the block finishes without an exception. ``preset`` is libx264's speed
    preset: a faster one (``"veryfast"``) suits live recording, where the encoder must keep
    up with the frames; the MPEG-4 fallback ignores it.
    """
    with atomic_path(path) as tmp:
        backend = _FfmpegH264 if prefer_h264 and h264_available() else _OpenCvMpeg4
        writer = backend(tmp, (int(size[0]), int(size[1])), float(fps), preset)
        try:
            yield writer
        finally:
            writer.close()

"""Recording from an EGL render target: an MP4 that reads back with every frame, in order
and upright, complete only after stop; screenshots that read back pixel for pixel and never
replace a file."""

import datetime as dt
import os
import time

import cv2
import numpy as np
import pytest

from aquarium.app import recorder as recorder_module
from aquarium.app.recorder import VideoRecorder, screenshot_name, write_screenshot
from aquarium.errors import AquariumError
from aquarium.render.context import RenderTarget

SIZE = (96, 64)
FPS = 30.0
BOTTOM = (30, 60, 220)  # rgb bytes of the lower half in every frame
# Limited-range YUV 4:2:0 conversion rounds each channel by up to ~2 levels and H.264 at
# CRF 18 keeps flat regions within a few more; 8 levels covers both, far below the 20-level
# steps between frames, so order and orientation are still checked.
CODEC_TOLERANCE = 8


def top_colour(k: int) -> tuple[int, int, int]:
    return (20 * k % 256, 200 - 10 * k, 50)


def draw_pattern(target: RenderTarget, k: int) -> None:
    """Frame ``k``: the top half (GL y up: the upper viewport) in ``top_colour(k)``, the
    bottom half in BOTTOM."""
    w, h = SIZE
    fb = target.framebuffer
    fb.use()
    fb.clear(*(c / 255 for c in BOTTOM), 1.0, viewport=(0, 0, w, h // 2))
    fb.clear(*(c / 255 for c in top_colour(k)), 1.0, viewport=(0, h // 2, w, h - h // 2))


def read_video(path):
    capture = cv2.VideoCapture(str(path))
    frames = []
    while True:
        ok, bgr = capture.read()
        if not ok:
            break
        frames.append(bgr[..., ::-1])
    capture.release()
    return frames


def centre_of(half: np.ndarray) -> np.ndarray:
    """Mean colour of the middle of an image half, away from the edge chroma bleeds into."""
    h, w = half.shape[:2]
    return half[h // 4: 3 * h // 4, w // 4: 3 * w // 4].reshape(-1, 3).mean(axis=0)


@pytest.fixture
def target(ctx):
    target = RenderTarget(ctx, SIZE)
    yield target
    target.release()


def test_a_recording_reads_back_with_every_frame_in_order_and_upright(ctx, target, tmp_path):
    path = tmp_path / "clip.mp4"
    recorder = VideoRecorder(ctx, SIZE, path, FPS)
    n = 12
    for k in range(n):
        draw_pattern(target, k)
        recorder.capture(target.framebuffer)
    assert recorder.recording and recorder.frames_captured == n
    assert not path.exists()  # only a temporary file while recording
    assert recorder.stop() == path
    assert not recorder.recording and recorder.frames_written == n
    assert recorder.stop() == path  # a second stop is harmless
    frames = read_video(path)
    assert len(frames) == n
    assert frames[0].shape == (SIZE[1], SIZE[0], 3)
    for k, frame in enumerate(frames):
        top, bottom = frame[: SIZE[1] // 2], frame[SIZE[1] // 2:]
        assert np.abs(centre_of(top) - top_colour(k)).max() <= CODEC_TOLERANCE, k
        assert np.abs(centre_of(bottom) - BOTTOM).max() <= CODEC_TOLERANCE, k
    assert [p.name for p in tmp_path.iterdir()] == ["clip.mp4"]  # no temporary file left


def test_a_slow_encoder_makes_capture_wait_and_no_frame_is_lost(ctx, target, tmp_path,
                                                                monkeypatch):
    real_writer = recorder_module.video_writer

    class SlowWriter:
        def __init__(self, inner):
            self.inner, self.codec = inner, inner.codec

        def write(self, rgb):
            time.sleep(0.02)  # slower than the capture loop below
            self.inner.write(rgb)

    def slow_video_writer(*args, **kwargs):
        context = real_writer(*args, **kwargs)

        class Wrapped:
            def __enter__(self):
                return SlowWriter(context.__enter__())

            def __exit__(self, *exc):
                return context.__exit__(*exc)

        return Wrapped()

    monkeypatch.setattr(recorder_module, "video_writer", slow_video_writer)
    path = tmp_path / "slow.mp4"
    recorder = VideoRecorder(ctx, SIZE, path, FPS, queue_frames=1)
    n = 10
    for k in range(n):
        draw_pattern(target, k)
        recorder.capture(target.framebuffer)
    recorder.stop()
    assert recorder.stalls > 0 and recorder.stall_seconds > 0
    assert recorder.frames_written == n
    assert len(read_video(path)) == n


def test_an_encoder_failure_is_raised_on_the_gl_thread_and_leaves_no_file(ctx, target, tmp_path,
                                                                          monkeypatch):
    real_writer = recorder_module.video_writer

    def failing_video_writer(*args, **kwargs):
        context = real_writer(*args, **kwargs)

        class Failing:
            codec = "h264"

            def __init__(self):
                self.count = 0

            def write(self, rgb):
                self.count += 1
                if self.count == 3:
                    raise OSError("No space left on device")

        class Wrapped:
            def __enter__(self):
                context.__enter__()
                return Failing()

            def __exit__(self, *exc):
                return context.__exit__(*exc)

        return Wrapped()

    monkeypatch.setattr(recorder_module, "video_writer", failing_video_writer)
    path = tmp_path / "broken.mp4"
    recorder = VideoRecorder(ctx, SIZE, path, FPS, queue_frames=1)
    with pytest.raises(RuntimeError, match="No space left on device"):
        for k in range(50):
            draw_pattern(target, k)
            recorder.capture(target.framebuffer)
            time.sleep(0.005)
    with pytest.raises(RuntimeError, match="broken.mp4"):
        recorder.stop()
    assert list(tmp_path.iterdir()) == []


def test_a_framebuffer_of_another_size_is_refused(ctx, tmp_path):
    other = RenderTarget(ctx, (SIZE[0] + 2, SIZE[1]))
    recorder = VideoRecorder(ctx, SIZE, tmp_path / "v.mp4", FPS)
    try:
        with pytest.raises(ValueError, match="98x64"):
            recorder.capture(other.framebuffer)
    finally:
        recorder.stop()
        other.release()


def test_a_recording_into_a_missing_folder_fails_in_one_line(ctx, tmp_path):
    with pytest.raises(AquariumError, match="does not exist"):
        VideoRecorder(ctx, SIZE, tmp_path / "missing" / "v.mp4", FPS)


def fixed_clock(moment):
    return lambda: moment


MOMENT = dt.datetime(2026, 12, 17, 4, 5, 6, 789123)


def test_screenshot_names_carry_the_time_to_the_millisecond():
    assert screenshot_name(MOMENT) == "aquarium-20261217-040506-789.png"
    assert screenshot_name(MOMENT.replace(microsecond=999)) == "aquarium-20261217-040506-000.png"


def test_a_screenshot_reads_back_with_the_framebuffer_size_and_pixels(ctx, target, tmp_path):
    draw_pattern(target, 3)
    # A pixel that breaks any symmetry: a flipped or mirrored image would not match.
    target.framebuffer.clear(1.0, 1.0, 1.0, 1.0, viewport=(2, SIZE[1] - 5, 3, 2))
    path = write_screenshot(target.framebuffer, tmp_path, clock=fixed_clock(MOMENT))
    assert path == tmp_path / "aquarium-20261217-040506-789.png"
    image = cv2.imread(str(path), cv2.IMREAD_UNCHANGED)[..., ::-1]
    assert image.shape == (SIZE[1], SIZE[0], 3)
    assert np.array_equal(image, target.read_rgb())
    assert (image[3:5, 2:5] == 255).all()


def test_a_screenshot_never_replaces_an_existing_file(ctx, target, tmp_path):
    taken = tmp_path / screenshot_name(MOMENT)
    taken.write_bytes(b"someone else's file")
    draw_pattern(target, 0)
    first = write_screenshot(target.framebuffer, tmp_path, clock=fixed_clock(MOMENT))
    second = write_screenshot(target.framebuffer, tmp_path, clock=fixed_clock(MOMENT))
    assert taken.read_bytes() == b"someone else's file"
    assert (first.name, second.name) == ("aquarium-20261217-040506-789-1.png",
                                         "aquarium-20261217-040506-789-2.png")
    assert cv2.imread(str(second)).shape == (SIZE[1], SIZE[0], 3)
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(
        [taken.name, first.name, second.name])


def test_a_screenshot_into_a_missing_folder_fails_in_one_line(ctx, target, tmp_path):
    with pytest.raises(AquariumError, match="does not exist"):
        write_screenshot(target.framebuffer, tmp_path / "nope")
    assert os.listdir(tmp_path) == []

"""Recording from an EGL render target: an MP4 that reads back with every frame, in order
and upright, complete only after stop; screenshots that read back pixel for pixel and never
replace a file."""

import datetime as dt
import os
import subprocess
import sys
import time

import cv2
import numpy as np
import pytest
from video_frames import decode_video

from aquarium.app import recorder as recorder_module
from aquarium.app.recorder import VideoRecorder, fit_inside, screenshot_name, write_screenshot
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
    w, h = target.size
    fb = target.framebuffer
    fb.use()
    fb.clear(*(c / 255 for c in BOTTOM), 1.0, viewport=(0, 0, w, h // 2))
    fb.clear(*(c / 255 for c in top_colour(k)), 1.0, viewport=(0, h // 2, w, h - h // 2))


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
    frames = decode_video(path)
    assert len(frames) == n
    assert frames[0].shape == (SIZE[1], SIZE[0], 3)
    for k, frame in enumerate(frames):
        top, bottom = frame[: SIZE[1] // 2], frame[SIZE[1] // 2:]
        assert np.abs(centre_of(top) - top_colour(k)).max() <= CODEC_TOLERANCE, k
        assert np.abs(centre_of(bottom) - BOTTOM).max() <= CODEC_TOLERANCE, k
    assert [p.name for p in tmp_path.iterdir()] == ["clip.mp4"]  # no temporary file left


def test_an_interrupt_mid_recording_still_completes_the_file(ctx, target, tmp_path):
    path = tmp_path / "interrupted.mp4"
    recorder = VideoRecorder(ctx, SIZE, path, FPS)
    with pytest.raises(KeyboardInterrupt):
        try:
            for k in range(20):
                draw_pattern(target, k)
                recorder.capture(target.framebuffer)
                if k == 7:
                    raise KeyboardInterrupt  # Ctrl+C between two frames
        finally:
            recorder.stop()
    frames = decode_video(path)
    assert len(frames) == 8
    assert np.abs(centre_of(frames[7][: SIZE[1] // 2]) - top_colour(7)).max() <= CODEC_TOLERANCE


EXIT_WITHOUT_STOP = """
import sys
from aquarium.app.recorder import VideoRecorder
from aquarium.render.context import RenderTarget, create_offscreen_context
ctx = create_offscreen_context()
target = RenderTarget(ctx, (96, 64))
recorder = VideoRecorder(ctx, (96, 64), sys.argv[1], 30.0)
for k in range(5):
    target.clear((0.2 * k, 0.5, 0.5))
    recorder.capture(target.framebuffer)
# no stop(): the interpreter exits with a frame still in GL memory
"""


def test_an_interpreter_that_exits_without_stop_still_completes_the_file(tmp_path):
    path = tmp_path / "forgotten.mp4"
    done = subprocess.run([sys.executable, "-P", "-c", EXIT_WITHOUT_STOP, str(path)],
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr[-2000:]
    assert done.stderr == ""
    assert len(decode_video(path)) == 5
    assert [p.name for p in tmp_path.iterdir()] == ["forgotten.mp4"]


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
    assert len(decode_video(path)) == n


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


def test_frames_fall_due_at_the_video_rate_whatever_the_window_rate(ctx, target, tmp_path):
    recorder = VideoRecorder(ctx, SIZE, tmp_path / "paced.mp4", FPS)
    window_fps, seconds = 144.0, 1.0  # a window drawing faster than the video
    for frame in range(int(window_fps * seconds)):
        if recorder.frame_due(frame / window_fps):
            recorder.capture(target.framebuffer)
    recorder.stop()
    # Video frame k shows time k / FPS: frames 0..29 fall within [0, 1) s.
    assert recorder.frames_written == int(FPS * seconds)
    assert len(decode_video(tmp_path / "paced.mp4")) == int(FPS * seconds)


def test_frames_of_another_size_are_scaled_inside_the_video_centred_on_black(ctx, tmp_path):
    # The window resized while recording: narrower (bars left and right), then twice as big.
    narrow = RenderTarget(ctx, (SIZE[0] // 2, SIZE[1]))
    big = RenderTarget(ctx, (2 * SIZE[0], 2 * SIZE[1]))
    same = RenderTarget(ctx, SIZE)
    path = tmp_path / "resized.mp4"
    recorder = VideoRecorder(ctx, SIZE, path, FPS)
    try:
        for k, target in enumerate([same, narrow, narrow, big, big, same]):
            draw_pattern(target, k)
            recorder.capture(target.framebuffer)
        recorder.stop()
    finally:
        for target in (narrow, big, same):
            target.release()
    frames = decode_video(path)
    assert len(frames) == 6 and all(f.shape == (SIZE[1], SIZE[0], 3) for f in frames)
    w, h = SIZE
    for k, frame in enumerate(frames):
        picture = frame[:, w // 4: 3 * w // 4] if k in (1, 2) else frame
        assert np.abs(centre_of(picture[: h // 2]) - top_colour(k)).max() <= CODEC_TOLERANCE
        assert np.abs(centre_of(picture[h // 2:]) - BOTTOM).max() <= CODEC_TOLERANCE
    for frame in frames[1:3]:  # the bars, away from the picture's edge
        bars = np.concatenate([frame[:, : w // 4 - 4], frame[:, 3 * w // 4 + 4:]])
        assert bars.max() <= CODEC_TOLERANCE


def test_fit_inside_keeps_the_aspect_and_centres():
    rgb = np.full((10, 40, 3), 200, dtype=np.uint8)  # 4:1 into 20x20: 20x5, rows 7..11
    frame = fit_inside(rgb, (20, 20))
    assert frame.shape == (20, 20, 3)
    assert (frame[7:12] == 200).all() and (frame[:7] == 0).all() and (frame[12:] == 0).all()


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

"""Cost of the ImGui panel a frame at 1280x720: building it, drawing it, and the GPU's work.

A panel docked at the left edge like the app's: a few lines of text, sliders and checkboxes,
and nine implot line plots of the last 10 s at 60 Hz (the selected fish's 9 pose parameters),
drawn by :class:`aquarium.app.imgui_renderer.ImGuiRenderer` into an EGL render target over an
already drawn frame. Per frame: ``build`` (``new_frame`` .. ``imgui.render``, Python + ImGui),
``draw`` (the renderer's GL submission, texture requests included) and ``finish`` (waiting for
the rasteriser: the UI's share of the GPU time, as the frame without UI is subtracted).
Prints ONE JSON line with the best and median over ``--repeats`` runs of ``--frames`` frames.

    python benchmarks/imgui_renderer.py [--frames 120] [--repeats 5]
"""

from __future__ import annotations

import argparse
import json
import statistics
import time

import numpy as np

# isort: off
from imgui_bundle import imgui, implot
# isort: on

from aquarium.app.imgui_renderer import ImGuiRenderer
from aquarium.render.context import RenderTarget, create_offscreen_context

SIZE = (1280, 720)
PANEL_WIDTH = 380
PLOTS = ("gx", "gy", "gz", "ry", "rz", "a0", "a1", "a2", "a3")
POINTS = 600  # 10 s at 60 Hz


def build_panel(frame: int, times: np.ndarray, series: np.ndarray, state: dict) -> None:
    """The panel of one frame (widgets only; nothing is drawn yet)."""
    imgui.new_frame()
    imgui.set_next_window_pos((0, 0))
    imgui.set_next_window_size((PANEL_WIDTH, SIZE[1]))
    imgui.begin("Aquarium", None, imgui.WindowFlags_.no_move | imgui.WindowFlags_.no_resize)
    imgui.text(f"frame {frame}   {60.0:.1f} fps   16.7 ms")
    imgui.text("fish 100   library default-library.json (42 segments)")
    _, state["scale"] = imgui.slider_float("time scale", state["scale"], 0.0, 4.0)
    for name in ("trails", "markers", "fog", "glass"):
        _, state[name] = imgui.checkbox(name, state[name])
    shift = frame % POINTS
    for name, values in zip(PLOTS, series, strict=True):
        if implot.begin_plot(name, (-1, 60), implot.Flags_.no_legend | implot.Flags_.no_menus):
            implot.plot_line(name, times, np.roll(values, -shift))
            implot.end_plot()
    imgui.end()
    imgui.render()


def measure(ctx, renderer, target, frames: int, with_ui: bool) -> dict:
    """Mean milliseconds per frame of each stage over ``frames`` frames."""
    rng = np.random.default_rng(0)
    times = np.linspace(-10.0, 0.0, POINTS, dtype=np.float32)
    series = np.cumsum(rng.normal(size=(len(PLOTS), POINTS)), axis=1).astype(np.float32)
    state = {"scale": 1.0, "trails": True, "markers": True, "fog": True, "glass": False}
    clock = {"build": 0.0, "draw": 0.0, "finish": 0.0}
    for frame in range(frames):
        target.clear((0.1, 0.2, 0.3))  # stands in for the scene's finished frame
        start = time.perf_counter()
        if with_ui:
            build_panel(frame, times, series, state)
        built = time.perf_counter()
        if with_ui:
            renderer.render(imgui.get_draw_data(), target.framebuffer)
        drawn = time.perf_counter()
        ctx.finish()
        done = time.perf_counter()
        clock["build"] += built - start
        clock["draw"] += drawn - built
        clock["finish"] += done - drawn
    return {key: 1e3 * value / frames for key, value in clock.items()}


def summary(runs: list[dict], key: str) -> dict:
    values = [run[key] for run in runs]
    return {"best": round(min(values), 3), "median": round(statistics.median(values), 3)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--frames", type=int, default=120)
    parser.add_argument("--repeats", type=int, default=5)
    args = parser.parse_args()
    ctx = create_offscreen_context()
    imgui.create_context()
    implot.create_context()
    io = imgui.get_io()
    io.set_ini_filename("")
    io.display_size = SIZE
    io.delta_time = 1 / 60
    renderer = ImGuiRenderer(ctx)
    target = RenderTarget(ctx, SIZE)
    measure(ctx, renderer, target, 10, with_ui=True)  # warm up: atlas, plot buffers
    draw_data = imgui.get_draw_data()
    runs = [measure(ctx, renderer, target, args.frames, with_ui=True) for _ in range(args.repeats)]
    bare = [measure(ctx, renderer, target, args.frames, with_ui=False)
            for _ in range(args.repeats)]
    for run in runs:
        run["total"] = run["build"] + run["draw"] + run["finish"]
    print(json.dumps({
        "benchmark": "imgui_renderer",
        "size": list(SIZE),
        "plots": len(PLOTS),
        "points_per_plot": POINTS,
        "vertices": draw_data.total_vtx_count,
        "indices": draw_data.total_idx_count,
        "draw_lists": draw_data.cmd_lists_count,
        "draw_commands": sum(len(cl.cmd_buffer) for cl in draw_data.cmd_lists),
        "ms_per_frame": {key: summary(runs, key) for key in ("build", "draw", "finish", "total")},
        "finish_ms_without_ui": summary(bare, "finish"),
        "frames": args.frames,
        "repeats": args.repeats,
        "gl_renderer": ctx.info["GL_RENDERER"],
    }))
    renderer.release()
    target.release()


if __name__ == "__main__":
    main()

"""Cost of the ImGui panel a frame at 1280x720: building it, drawing it, and the GPU's work.

Two panels docked at the left edge like the app's (330 px wide, full height): ``text`` (a few
lines of text, sliders, checkboxes and buttons: the panel with no fish selected) and ``plots``
(the same plus nine implot line plots of the last 10 s at 60 Hz: the selected fish's 9 pose
parameters). Each is drawn by :class:`aquarium.app.imgui_renderer.ImGuiRenderer` into an EGL
render target over an already drawn frame. Per frame: ``build`` (``new_frame`` ..
``imgui.render``, Python + ImGui), ``draw`` (the renderer's GL submission, texture requests
included; llvmpipe bins triangles here) and ``finish`` (waiting for the rasteriser).
``all_textured`` repeats each with every triangle drawn by the textured shader (no separate
untextured runs), interleaved with the default so that load from elsewhere hits both alike.
Prints ONE JSON line with the best and median over ``--repeats`` runs of ``--frames`` frames.

    python benchmarks/imgui_renderer.py [--frames 100] [--repeats 5]
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import time

import numpy as np

# isort: off
from imgui_bundle import imgui, implot
# isort: on

from aquarium.app.imgui_renderer import MIN_UNTEXTURED_AREA, ImGuiRenderer
from aquarium.render.context import RenderTarget, create_offscreen_context

SIZE = (1280, 720)
PANEL_WIDTH = 330
PLOTS = ("gx", "gy", "gz", "ry", "rz", "a0", "a1", "a2", "a3")
POINTS = 600  # 10 s at 60 Hz
STAGES = ("build", "draw", "finish", "total")


class Panel:
    """The widgets of one frame (nothing is drawn until the renderer runs)."""

    def __init__(self, plots: bool):
        rng = np.random.default_rng(0)
        self.plots = plots
        self.times = np.linspace(-10.0, 0.0, POINTS, dtype=np.float32)
        self.series = np.cumsum(rng.normal(size=(len(PLOTS), POINTS)), axis=1).astype(np.float32)
        self.state = {"fish": 100, "scale": 1.0, "trails": True, "markers": True, "fog": True,
                      "glass": False}

    def build(self, frame: int) -> None:
        state = self.state
        imgui.new_frame()
        imgui.set_next_window_pos((0, 0))
        imgui.set_next_window_size((PANEL_WIDTH, SIZE[1]))
        imgui.begin("Aquarium", None, imgui.WindowFlags_.no_move | imgui.WindowFlags_.no_resize)
        imgui.text(f"frame {frame}   {60.0:.1f} fps   16.7 ms")
        imgui.text("sim 1.2  upload 2.3  draw 9.8 ms")
        imgui.text("library default-library.json (42 segments)")
        _, state["fish"] = imgui.slider_int("fish", state["fish"], 0, 1000)
        _, state["scale"] = imgui.slider_float("time scale", state["scale"], 0.0, 4.0)
        imgui.button("Pause (Space)")
        imgui.same_line()
        imgui.button("Step (.)")
        for name in ("trails", "markers", "fog", "glass"):
            _, state[name] = imgui.checkbox(name, state[name])
        imgui.button("Screenshot (P)")
        imgui.same_line()
        imgui.button("Record (V)")
        if self.plots:
            shift = frame % POINTS
            flags = implot.Flags_.no_legend | implot.Flags_.no_menus
            for name, values in zip(PLOTS, self.series, strict=True):
                if implot.begin_plot(name, (-1, 60), flags):
                    implot.plot_line(name, self.times, np.roll(values, -shift))
                    implot.end_plot()
        imgui.end()
        imgui.render()


def measure(ctx, renderer, target, panel: Panel, frames: int) -> dict:
    """Mean milliseconds per frame of each stage over ``frames`` frames."""
    clock = dict.fromkeys(STAGES, 0.0)
    for frame in range(frames):
        target.clear((0.1, 0.2, 0.3))  # stands in for the scene's finished frame
        ctx.finish()
        start = time.perf_counter()
        panel.build(frame)
        built = time.perf_counter()
        renderer.render(imgui.get_draw_data(), target.framebuffer)
        drawn = time.perf_counter()
        ctx.finish()
        done = time.perf_counter()
        clock["build"] += built - start
        clock["draw"] += drawn - built
        clock["finish"] += done - drawn
        clock["total"] += done - start
    return {key: 1e3 * value / frames for key, value in clock.items()}


def summary(runs: list[dict]) -> dict:
    return {key: {"best": round(min(r[key] for r in runs), 3),
                  "median": round(statistics.median(r[key] for r in runs), 3)} for key in STAGES}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--frames", type=int, default=100)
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
    result = {"benchmark": "imgui_renderer", "size": list(SIZE), "panel_width": PANEL_WIDTH,
              "plot_count": len(PLOTS), "points_per_plot": POINTS}
    for name in ("text", "plots"):
        panel = Panel(plots=name == "plots")
        measure(ctx, renderer, target, panel, 10)  # warm up: atlas, plot buffers
        draw_data = imgui.get_draw_data()
        split, whole = [], []
        for _ in range(args.repeats):
            renderer.min_untextured_area = MIN_UNTEXTURED_AREA
            split.append(measure(ctx, renderer, target, panel, args.frames))
            calls = dict(renderer.draw_calls)
            renderer.min_untextured_area = math.inf
            whole.append(measure(ctx, renderer, target, panel, args.frames))
        result[name] = {
            "vertices": draw_data.total_vtx_count,
            "indices": draw_data.total_idx_count,
            "draw_calls": calls,
            "ms_per_frame": summary(split),
            "all_textured_ms_per_frame": summary(whole),
        }
    result |= {"frames": args.frames, "repeats": args.repeats,
               "gl_renderer": ctx.info["GL_RENDERER"]}
    print(json.dumps(result))
    renderer.release()
    target.release()


if __name__ == "__main__":
    main()

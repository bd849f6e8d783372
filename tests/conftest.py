"""Shared fixtures: numerical slips raise, every generator is seeded.

Tests that start ``python`` pass ``-P``: without it ``-m`` and ``-c`` put the working directory
first on the path, and from the checkout's root that imports the source tree instead of the
installed package, whose ``shaders/`` and ``assets/`` exist only as installed.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

TESTS = Path(__file__).resolve().parent


@pytest.fixture(autouse=True)
def _strict_numpy():
    with np.errstate(divide="raise", invalid="raise", over="raise", under="ignore"):
        yield


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(20261212)


@pytest.fixture(scope="session")
def gl_context():
    """One EGL offscreen GL context for the whole session (renderer tests)."""
    from aquarium.render.context import create_offscreen_context

    ctx = create_offscreen_context()
    yield ctx
    ctx.release()


@pytest.fixture
def ctx(gl_context):
    """The session context, checked for pending GL errors before and after the test."""
    assert gl_context.error == "GL_NO_ERROR"
    yield gl_context
    assert gl_context.error == "GL_NO_ERROR"


@pytest.fixture(scope="module")
def scene(gl_context):
    """One Scene (default tank and fish model) per test module."""
    from aquarium.render.scene import Scene

    scene = Scene(gl_context)
    yield scene
    scene.release()


@pytest.fixture
def ui(ctx):
    """A fresh ImGui context (no ini file, 60 Hz frames) and our renderer for it, no window."""
    from imgui_bundle import imgui

    from aquarium.app.imgui_renderer import ImGuiRenderer

    context = imgui.create_context()
    io = imgui.get_io()
    io.set_ini_filename("")
    io.delta_time = 1 / 60
    renderer = ImGuiRenderer(ctx)
    yield renderer
    renderer.release()
    imgui.destroy_context(context)

"""Shared fixtures: numerical slips raise, every generator is seeded."""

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

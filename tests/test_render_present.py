"""The present pass copies a picture into another framebuffer pixel for pixel."""

from __future__ import annotations

import numpy as np
import pytest

from aquarium.render.context import RenderTarget
from aquarium.render.present_pass import PresentPass


@pytest.fixture
def present(ctx):
    present = PresentPass(ctx)
    yield present
    present.release()


def test_the_copy_is_exact_and_the_right_way_up(ctx, rng, present):
    size = (97, 61)  # odd sizes: no row or column may be lost or doubled
    pixels = rng.integers(0, 256, (size[1], size[0], 4), dtype=np.uint8)
    image = ctx.texture(size, 4, pixels.tobytes())
    target = RenderTarget(ctx, size)
    try:
        target.clear((0.0, 0.0, 0.0))
        present.draw(image, target.framebuffer)
        # texture rows go bottom-up like the framebuffer's; read_rgba flips both to image order
        np.testing.assert_array_equal(target.read_rgba(), pixels[::-1])
    finally:
        target.release()
        image.release()


def test_a_region_copies_only_inside_it(ctx, rng, present):
    size = (64, 40)
    pixels = rng.integers(0, 256, (size[1], size[0], 4), dtype=np.uint8)
    image = ctx.texture(size, 4, pixels.tobytes())
    target = RenderTarget(ctx, size)
    try:
        target.clear((0.0, 0.0, 0.0))
        present.draw(image, target.framebuffer, region=(20, 0, 44, 40))
        copied = target.read_rgba().copy()  # read_rgba reuses its array
        present.draw(image, target.framebuffer)  # and the box is gone afterwards
        whole = target.read_rgba()
    finally:
        target.release()
        image.release()
    np.testing.assert_array_equal(copied[:, 20:], pixels[::-1][:, 20:])
    assert not copied[:, :20, :3].any()
    np.testing.assert_array_equal(whole, pixels[::-1])

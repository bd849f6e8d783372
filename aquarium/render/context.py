"""GL contexts and render targets.

The scene code draws into whatever framebuffer it is handed, so a window (which owns its own
context and its screen framebuffer) reuses it unchanged; offscreen rendering (tests, the CLI,
benchmarks) uses an EGL standalone context and a :class:`RenderTarget`.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator

import moderngl
import numpy as np

from aquarium.errors import AquariumError

GL_VERSION = 330


def create_offscreen_context() -> moderngl.Context:
    """A standalone GL 3.3+ core context through EGL: no display needed (Mesa llvmpipe here).

    Raises :class:`AquariumError` (one line) when the system has no working EGL.
    """
    try:
        return moderngl.create_standalone_context(require=GL_VERSION, backend="egl")
    except Exception as err:  # moderngl/glcontext raise plain Exceptions for a missing EGL
        raise AquariumError(
            f"cannot create an offscreen OpenGL context through EGL ({' '.join(str(err).split())});"
            " install Mesa's EGL (libegl1 libegl-mesa0 libgl1-mesa-dri)"
        ) from None


def check_gl_error(ctx: moderngl.Context, where: str) -> None:
    """Raise RuntimeError if GL has an error pending (reading it also clears it)."""
    error = ctx.error
    if error != "GL_NO_ERROR":
        raise RuntimeError(f"{where}: {error}")


class RenderTarget:
    """An offscreen framebuffer: RGBA8 colour, an optional int32 ID attachment and depth.

    The ID attachment (colour attachment 1) holds ``fish index + 1`` where a fish is drawn and
    0 elsewhere: a mask for tests and picking. ``samples`` > 0 renders multisampled into
    renderbuffers and resolves into single-sampled textures on read (no IDs then: integer
    samples cannot be averaged).

    Parameters
    ----------
    ctx : the context to allocate in.
    size : (width, height) pixels.
    ids : whether to keep the ID attachment.
    samples : 0 (none) or the MSAA sample count.
    """

    def __init__(
        self, ctx: moderngl.Context, size: tuple[int, int], *, ids: bool = False, samples: int = 0
    ):
        if ids and samples:
            raise ValueError("a multisampled target cannot carry an ID attachment")
        self.ctx = ctx
        self.size = (int(size[0]), int(size[1]))
        self.samples = int(samples)
        self.colour = ctx.texture(self.size, 4)
        self.ids = ctx.texture(self.size, 1, dtype="i4") if ids else None
        if self.samples:
            self._ms_colour = ctx.renderbuffer(self.size, 4, samples=self.samples)
            self._ms_depth = ctx.depth_renderbuffer(self.size, samples=self.samples)
            self.framebuffer = ctx.framebuffer([self._ms_colour], self._ms_depth)
            self._resolved = ctx.framebuffer([self.colour])
        else:
            self.depth = ctx.depth_renderbuffer(self.size)
            attachments = [self.colour] + ([self.ids] if self.ids is not None else [])
            self.framebuffer = ctx.framebuffer(attachments, self.depth)
            self._resolved = self.framebuffer
        # moderngl clears every attachment with the same float colour, which would leave float
        # bits in the integer IDs; a framebuffer of the IDs alone is cleared to 0 on its own.
        self._ids_only = ctx.framebuffer([self.ids]) if self.ids is not None else None
        self._rgba = np.empty((self.size[1], self.size[0], 4), dtype=np.uint8)

    def clear(self, colour: tuple[float, float, float]) -> None:
        """Clear colour to ``colour`` (rgb 0..1, opaque), depth to far and IDs to 0."""
        # Bind first: moderngl's clear rebinds whatever was bound before, which may be a
        # framebuffer released since (GL_INVALID_OPERATION).
        self.framebuffer.use()
        self.framebuffer.clear(*colour, 1.0, depth=1.0)
        if self._ids_only is not None:
            self._ids_only.clear(0.0, 0.0, 0.0, 0.0)
        self.framebuffer.use()

    def use(self) -> None:
        self.framebuffer.use()

    def _resolve(self) -> None:
        if self.samples:
            self.ctx.copy_framebuffer(self._resolved, self.framebuffer)

    def read_rgba(self) -> np.ndarray:
        """(height, width, 4) uint8, top row first (image order). The array is reused by the
        next call; copy it to keep it."""
        self._resolve()
        self._resolved.read_into(self._rgba, components=4, attachment=0)
        return self._rgba[::-1]

    def read_rgb(self) -> np.ndarray:
        """(height, width, 3) uint8, top row first; a fresh array."""
        return np.ascontiguousarray(self.read_rgba()[..., :3])

    def read_ids(self) -> np.ndarray:
        """(height, width) int32 of fish index + 1 (0 = no fish), top row first."""
        if self.ids is None:
            raise ValueError("this render target has no ID attachment")
        raw = self.framebuffer.read(components=1, attachment=1, dtype="i4")
        return np.frombuffer(raw, dtype=np.int32).reshape(self.size[1], self.size[0])[::-1].copy()

    def release(self) -> None:
        if self.ctx.fbo in (self.framebuffer, self._resolved, self._ids_only):
            # Never leave a released framebuffer bound; a standalone context has no screen
            # object, so wrap the default framebuffer (0).
            (self.ctx.screen or self.ctx.detect_framebuffer(0)).use()
        for obj in (self.framebuffer, self._resolved, self._ids_only, self.colour, self.ids):
            if obj is not None:
                obj.release()
        for name in ("depth", "_ms_colour", "_ms_depth"):
            if hasattr(self, name):
                getattr(self, name).release()


@contextlib.contextmanager
def translucent_writes(framebuffer: moderngl.Framebuffer, *, ids: bool) -> Iterator[None]:
    """Within the block, draws leave depth alone and write the IDs only if ``ids``.

    For translucent passes: what lies behind must stay visible to later draws (no depth
    writes), and a sheen over a fish must not erase its ID (blending does not apply to integer
    attachments). moderngl keeps both masks per framebuffer and applies them when it is bound.
    """
    saved_colour, saved_depth = framebuffer.color_mask, framebuffer.depth_mask
    several = len(saved_colour) > 1 and isinstance(saved_colour[0], tuple)
    if several and not ids:
        framebuffer.color_mask = (saved_colour[0], *[(False,) * 4] * (len(saved_colour) - 1))
    framebuffer.depth_mask = False
    framebuffer.use()
    try:
        yield
    finally:
        framebuffer.color_mask = saved_colour
        framebuffer.depth_mask = saved_depth
        framebuffer.use()

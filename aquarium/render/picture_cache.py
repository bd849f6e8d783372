"""A kept copy of a target's colour and depth, for a key: the scene's cached tank for a still
camera (copies between targets of one format are cheap, docs/GL-NOTES.md)."""

from __future__ import annotations

import moderngl


class PictureCache:
    """Holds at most one picture (colour and depth) and the ``key`` it was stored under; the
    key's second item is the target's ``(size, samples)``, which the copy must match."""

    def __init__(self, ctx: moderngl.Context):
        self.ctx = ctx
        self.key: tuple | None = None
        self._copy: moderngl.Framebuffer | None = None
        self._shape: tuple | None = None

    def holds(self, key: tuple) -> bool:
        return self.key is not None and self.key == key

    def store(self, framebuffer: moderngl.Framebuffer, key: tuple) -> None:
        """Copy ``framebuffer`` in, under ``key``; ``framebuffer`` is bound again after."""
        shape = key[1]
        if self._copy is None or self._shape != shape:
            self.release()
            size, samples = shape
            self._copy = self.ctx.framebuffer(
                [self.ctx.renderbuffer(size, 4, samples=samples)],
                self.ctx.depth_renderbuffer(size, samples=samples),
            )
            self._shape = shape
        self.ctx.copy_framebuffer(self._copy, framebuffer)
        framebuffer.use()
        self.key = key

    def restore(self, framebuffer: moderngl.Framebuffer) -> None:
        """Copy the kept picture into ``framebuffer`` and bind it."""
        self.ctx.copy_framebuffer(framebuffer, self._copy)
        framebuffer.use()

    def forget(self) -> None:
        """Drop the key (the next ``holds`` is false); the storage stays for reuse."""
        self.key = None

    def release(self) -> None:
        if self._copy is not None:
            for attachment in (*self._copy.color_attachments, self._copy.depth_attachment):
                attachment.release()
            self._copy.release()
        self._copy = None
        self._shape = None
        self.key = None

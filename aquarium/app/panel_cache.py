"""The panel's pixels, kept between frames and redrawn a few times a second.

ImGui's panel is opaque and most of its pixels are its background; on a software rasteriser
drawing it costs more than copying its kept pixels (docs/GL-NOTES.md). What it shows changes
when the user acts (then it is redrawn that very frame, so hover and clicks answer at once)
and when its figures move (frame time, the selected fish's plots), which nobody reads faster
than :data:`REFRESH_S`. Everything else ImGui draws (labels beside markers, the recording
indicator, popups, tooltips) is drawn afresh every frame over the copy.
"""

from __future__ import annotations

import math

import moderngl

from aquarium.app.imgui_renderer import ImGuiRenderer
from aquarium.app.panel import PANEL_TITLE
from aquarium.render.present_pass import PresentPass

#: The longest the panel's kept pixels are shown before they are redrawn, s.
REFRESH_S = 0.1


def split_panel_lists(draw_data) -> tuple[list, list]:
    """``draw_data.cmd_lists`` split into the panel's (its window and child windows) and the
    rest, each in draw order."""
    panel, rest = [], []
    for draw_list in draw_data.cmd_lists:
        owner = draw_list._owner_name
        mine = owner == PANEL_TITLE or owner.startswith(PANEL_TITLE + "/")
        (panel if mine else rest).append(draw_list)
    return panel, rest


class PanelCache:
    """An RGBA target of the window's framebuffer size holding the panel as last drawn.

    Parameters
    ----------
    ctx : the window's GL context.
    renderer : draws ImGui's lists (and owns its textures).
    present : the pixel-for-pixel copy into the window.
    """

    def __init__(self, ctx: moderngl.Context, renderer: ImGuiRenderer, present: PresentPass):
        self.ctx = ctx
        self.renderer = renderer
        self.present = present
        self._texture: moderngl.Texture | None = None
        self._framebuffer: moderngl.Framebuffer | None = None
        self._drawn_at = -math.inf
        self._key: tuple | None = None
        self.redraws = 0  # how many times the panel was drawn (for tests and stats)

    def due(self, now: float, acted: bool, key: tuple) -> bool:
        """Whether the panel must be laid out and redrawn at ``now`` (s, any monotonic
        clock): the user ``acted`` this frame, what it depends on (``key``: sizes, its
        rectangle, the view) changed, or :data:`REFRESH_S` passed."""
        return acted or key != self._key or now - self._drawn_at >= REFRESH_S

    def redraw(self, draw_data, panel_lists: list, size: tuple[int, int], now: float,
               key: tuple) -> None:
        """Draw ``panel_lists`` of ``draw_data`` alone into the kept pixels (framebuffer
        ``size``), transparent elsewhere."""
        if self._texture is None or self._texture.size != size:
            self.release()
            self._texture = self.ctx.texture(size, 4)
            self._framebuffer = self.ctx.framebuffer(color_attachments=[self._texture])
        previous = self.ctx.fbo
        self._framebuffer.clear(0.0, 0.0, 0.0, 0.0)
        self.renderer.render(draw_data, self._framebuffer, panel_lists)
        if previous is not None:
            previous.use()
        self._drawn_at, self._key = now, key
        self.redraws += 1

    def draw(self, framebuffer: moderngl.Framebuffer, region: tuple[int, int, int, int]) -> None:
        """Copy the kept pixels inside ``region`` (x, y, width, height, GL pixels) into
        ``framebuffer`` (of the same size), replacing what is there."""
        self.present.draw(self._texture, framebuffer, region)

    def forget(self) -> None:
        """Redraw at the next :meth:`due`, whatever happened."""
        self._key = None

    def release(self) -> None:
        for obj in (self._framebuffer, self._texture):
            if obj is not None:
                obj.release()
        self._texture = self._framebuffer = None
        self._key = None

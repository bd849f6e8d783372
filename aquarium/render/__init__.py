"""The moderngl renderer: contexts and render targets, cameras, the tank, the fish, markers,
and capture to PNG/MP4.

Public surface::

    from aquarium.render import (
        create_offscreen_context, RenderTarget, Scene, Lighting,
        OrbitCamera, OrthoCamera, write_png, video_writer,
    )
"""

from aquarium.lazy_exports import lazy_exports

_HOMES = {
    "Camera": "aquarium.render.cameras",
    "Lighting": "aquarium.render.scene",
    "OrbitCamera": "aquarium.render.cameras",
    "OrthoCamera": "aquarium.render.cameras",
    "RenderTarget": "aquarium.render.context",
    "Scene": "aquarium.render.scene",
    "check_gl_error": "aquarium.render.context",
    "create_offscreen_context": "aquarium.render.context",
    "video_writer": "aquarium.media",
    "write_png": "aquarium.media",
}
__all__ = sorted(_HOMES)
__getattr__, __dir__ = lazy_exports(__name__, _HOMES)

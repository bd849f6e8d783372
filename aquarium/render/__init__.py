"""The moderngl renderer: contexts and render targets, cameras, the tank, the fish, markers,
and capture to PNG/MP4.

Public surface::

    from aquarium.render import (
        create_offscreen_context, RenderTarget, Scene, Lighting,
        OrbitCamera, OrthoCamera, write_png, video_writer,
    )
"""

from aquarium.media import video_writer, write_png
from aquarium.render.cameras import Camera, OrbitCamera, OrthoCamera
from aquarium.render.context import RenderTarget, check_gl_error, create_offscreen_context
from aquarium.render.scene import Lighting, Scene

__all__ = [
    "Camera",
    "Lighting",
    "OrbitCamera",
    "OrthoCamera",
    "RenderTarget",
    "Scene",
    "check_gl_error",
    "create_offscreen_context",
    "video_writer",
    "write_png",
]

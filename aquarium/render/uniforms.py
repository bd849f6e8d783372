"""Uniform blocks declared once in Python; the numpy dtype and the std140 GLSL both derive
from that one declaration, so byte offsets are never counted by hand.

The ``Frame`` block carries what every pass needs each frame: camera, light, water, tank and
the clock.
"""

from __future__ import annotations

from dataclasses import dataclass

import moderngl
import numpy as np

from aquarium.render.shaders import register_generated

# GLSL type -> (numpy base type, number of components, std140 alignment in bytes, array shape)
_TYPES = {
    "float": ("f4", 1, 4, ()),
    "int": ("i4", 1, 4, ()),
    "vec2": ("f4", 2, 8, (2,)),
    "vec3": ("f4", 3, 16, (3,)),
    "vec4": ("f4", 4, 16, (4,)),
    "ivec4": ("i4", 4, 16, (4,)),
    "mat4": ("f4", 16, 16, (4, 4)),
}


@dataclass(frozen=True)
class UniformBlock:
    """A std140 uniform block: ``name``, its GLSL ``instance`` name and ``fields``
    ((glsl_type, field_name), ...). Only scalar, vector and mat4 members are allowed."""

    name: str
    fields: tuple[tuple[str, str], ...]
    binding: int

    @property
    def dtype(self) -> np.dtype:
        """A numpy structured dtype with std140 offsets (matrices stored column-major)."""
        names, formats, offsets = [], [], []
        offset = 0
        for glsl_type, field in self.fields:
            base, count, align, shape = _TYPES[glsl_type]
            offset = -(-offset // align) * align
            names.append(field)
            formats.append((base, shape) if shape else base)
            offsets.append(offset)
            offset += 4 * count
        size = -(-offset // 16) * 16
        return np.dtype({"names": names, "formats": formats, "offsets": offsets, "itemsize": size})

    def glsl(self) -> str:
        """The GLSL declaration of this block (std140, explicit member list)."""
        members = "\n".join(f"    {glsl_type} {field};" for glsl_type, field in self.fields)
        return f"layout(std140) uniform {self.name} {{\n{members}\n}};\n"

    def pack(self, **values) -> bytes:
        """Bytes of one block; every field must be given. Matrices are given row-major (as
        numpy writes them) and transposed here to GLSL's column-major order."""
        missing = {field for _, field in self.fields} - values.keys()
        extra = values.keys() - {field for _, field in self.fields}
        if missing or extra:
            raise KeyError(f"{self.name}: missing {sorted(missing)}, unknown {sorted(extra)}")
        record = np.zeros((), dtype=self.dtype)
        for glsl_type, field in self.fields:
            value = np.asarray(values[field])
            record[field] = value.T if glsl_type == "mat4" else value
        return record.tobytes()

    def bind(self, program: moderngl.Program) -> None:
        """Point ``program``'s copy of this block (if it uses it) at this block's binding."""
        if self.name in program:
            program[self.name].binding = self.binding


FRAME = UniformBlock(
    name="Frame",
    binding=0,
    fields=(
        ("mat4", "view_projection"),
        # xyz camera position (w = 1) for a perspective camera, or the direction the camera
        # looks along (w = 0) for an orthographic one: the fog needs the ray through a point.
        ("vec4", "camera"),
        ("vec4", "light_direction"),  # xyz unit vector towards the light
        ("vec4", "light_colour"),
        ("vec4", "ambient_top"),  # ambient light from above (water surface) ...
        ("vec4", "ambient_bottom"),  # ... and from below (light bounced off the sand)
        ("vec4", "water_colour"),  # rgb, a = extinction per metre of water
        ("vec4", "tank_lower"),
        ("vec4", "tank_upper"),
        ("vec2", "viewport"),
        ("float", "depth_darkening"),  # how much darker the water is at the floor (0..1)
        ("float", "time_s"),  # the scene's clock (s): caustics, shafts, bubbles move with it
        # caustics.glsl: xyz per layer 1 / tile and its drift so far; a.w strength, b.w gain
        ("vec4", "caustic_a"),
        ("vec4", "caustic_b"),
        # rgb the water's colour just under the surface, lit from above; a how much of it
        # (0: the water is water_colour throughout)
        ("vec4", "water_shallow"),
    ),
)

register_generated("frame_block.glsl", FRAME.glsl())

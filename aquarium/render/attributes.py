"""Vertex attribute names, in one place: the shaders declare exactly these inputs and the
program builder checks after linking that every expected one exists."""

# Static meshes (tank, markers).
POSITION = "in_position"  # vec3, metres
NORMAL = "in_normal"  # vec3, unit
UV = "in_uv"  # vec2
COLOUR = "in_colour"  # vec4 (markers: per instance)
OFFSET = "in_offset"  # vec3 per instance (marker cube centre, metres)

# The fish: per vertex, 12 control-point indices and three weight sets over them (position and
# the two surface tangents), packed four to an attribute; per instance, the fish's row in the
# control-net texture.
FISH_INDICES = ("in_index0", "in_index1", "in_index2")  # ivec4 each
FISH_WEIGHTS = ("in_weight0", "in_weight1", "in_weight2")  # vec4 each
FISH_WEIGHTS_DU = ("in_du0", "in_du1", "in_du2")
FISH_WEIGHTS_DV = ("in_dv0", "in_dv1", "in_dv2")
FISH_UV_PART = "in_uv_part"  # vec3: u, v, part (0 body, 1 fin)
FISH_INSTANCE = "in_fish"  # int per instance

FISH_VERTEX = (*FISH_INDICES, *FISH_WEIGHTS, *FISH_WEIGHTS_DU, *FISH_WEIGHTS_DV, FISH_UV_PART)
"""The per-vertex fish attributes, in the order the vertex buffer interleaves them."""

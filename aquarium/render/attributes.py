"""Vertex attribute names, in one place: the shaders declare exactly these inputs and the
program builder checks after linking that every expected one exists."""

# Static meshes (tank, markers).
POSITION = "in_position"  # vec3, metres
NORMAL = "in_normal"  # vec3, unit
UV = "in_uv"  # vec2
COLOUR = "in_colour"  # vec4 (markers: per instance)
OFFSET = "in_offset"  # vec3 per instance (marker cube centre, metres)

# The fish. Bodies (aquarium.body.SeparableBody): per vertex the first ring and ring point
# and the factors along and around; fins: 8 control-point indices and three weight sets over
# them (position and the two in-plane tangents), four to an attribute.
BODY_RING_POINT = "in_ring_point"  # ivec2: first ring, first ring point
BODY_ALONG = ("in_along", "in_along_du", "in_along_dv")  # vec4 each
BODY_AROUND = ("in_around", "in_around_dv")  # vec3 each
FIN_INDICES = ("in_index0", "in_index1")  # ivec4 each
FIN_WEIGHTS = ("in_weight0", "in_weight1", "in_du0", "in_du1", "in_dv0", "in_dv1")  # vec4 each
FISH_UV = UV  # vec2: body u along, v around; fins along the fin, base -> tip

BODY_VERTEX = (BODY_RING_POINT, *BODY_ALONG, *BODY_AROUND, FISH_UV)
"""The per-vertex body attributes, in the order the vertex buffer interleaves them."""
FIN_VERTEX = (*FIN_INDICES, *FIN_WEIGHTS, FISH_UV)
"""The per-vertex fin attributes, in the order the vertex buffer interleaves them."""

# Per instance: the fish's row in the control-net texture and its looks.
FISH_INSTANCE = "in_fish"  # int
FISH_MATERIAL = "in_material"  # vec4: pattern layer, mirrored, specular, shininess
FISH_FIN_COLOUR = "in_fin_colour"  # vec4: fin rgb, opacity
FISH_TINT = "in_tint"  # vec3: multiplier on the pattern colours
INSTANCE = (FISH_INSTANCE, FISH_MATERIAL, FISH_FIN_COLOUR, FISH_TINT)
"""The per-instance fish attributes, in the order the instance buffer interleaves them."""

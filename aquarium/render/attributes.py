"""Vertex attribute names, in one place: the shaders declare exactly these inputs and the
program builder checks after linking that every expected one exists."""

# Static meshes (tank, markers).
POSITION = "in_position"  # vec3, metres
NORMAL = "in_normal"  # vec3, unit
UV = "in_uv"  # vec2
COLOUR = "in_colour"  # vec4 (markers: per instance)
OFFSET = "in_offset"  # vec3 per instance (marker cube centre, metres)
# Dear ImGui's vertices (shaders/imgui.vert) use POSITION as vec2 display pixels, UV, and
# COLOUR as 4 normalised unsigned bytes.

# The fish, over the rows of its ring frames (aquarium.render.fish_geometry). Bodies
# (aquarium.body.SeparableBody): per vertex the first of its 4 rings, the factors along u and
# the combinations of a ring's 3 frame rows around v; fins: 6 frame-row indices and three
# weight sets over them (position and the two in-plane tangents), three to an attribute.
BODY_RING = "in_ring"  # int: the first ring
BODY_ALONG = ("in_along", "in_along_du", "in_along_dv")  # vec4 each
BODY_AROUND = ("in_around", "in_around_dv")  # vec3 each, over centre, left, up
FIN_INDICES = ("in_index0", "in_index1")  # ivec3 each
FIN_WEIGHTS = ("in_weight0", "in_weight1", "in_du0", "in_du1", "in_dv0", "in_dv1")  # vec3 each
FISH_UV = UV  # vec2: body u along, v around; fins along the fin, base -> tip

BODY_VERTEX = (BODY_RING, *BODY_ALONG, *BODY_AROUND, FISH_UV)
"""The per-vertex body attributes, in the order the vertex buffer interleaves them."""
FIN_VERTEX = (*FIN_INDICES, *FIN_WEIGHTS, FISH_UV)
"""The per-vertex fin attributes, in the order the vertex buffer interleaves them."""

# Per instance: the fish's row in the ring-frame texture and its looks.
FISH_INSTANCE = "in_fish"  # int
FISH_MATERIAL = "in_material"  # vec4: pattern layer, mirrored, specular, shininess
FISH_FIN_COLOUR = "in_fin_colour"  # vec4: fin rgb, opacity
FISH_TINT = "in_tint"  # vec3: multiplier on the pattern colours
INSTANCE = (FISH_INSTANCE, FISH_MATERIAL, FISH_FIN_COLOUR, FISH_TINT)
"""The per-instance fish attributes, in the order the instance buffer interleaves them."""

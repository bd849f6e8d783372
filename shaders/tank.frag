#version 330 core
// Floor (gravel texture) and walls; lighting and water come interpolated from the vertices.
// With CAUSTICS the floor's direct light is focused into moving caustics per pixel.
#include "frame_block.glsl"
#if defined(CAUSTICS)
#include "caustics.glsl"
#endif

#define SURFACE_FLOOR 0

uniform int u_surface;
uniform sampler2D u_gravel;
uniform float u_gravel_tile;  // metres of floor one texture repeat covers

in vec3 v_world;
in vec3 v_lit;
in vec4 v_water;
#if defined(CAUSTICS)
in float v_direct_share;
#endif

layout(location = 0) out vec4 out_colour;
layout(location = 1) out int out_id;

void main() {
#if defined(CAUSTICS)
    // ambient + c * direct = (ambient + direct) * (1 + (c - 1) * share)
    vec3 colour = v_lit * (1.0 + (caustic_light(v_world) - 1.0) * v_direct_share);
#else
    vec3 colour = v_lit;
#endif
    if (u_surface == SURFACE_FLOOR) {
        colour *= texture(u_gravel, v_world.xz / u_gravel_tile).rgb;
    }
    out_colour = vec4(v_water.rgb + v_water.a * colour, 1.0);
    out_id = 0;
}

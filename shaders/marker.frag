#version 330 core
// Markers are lit plainly so that their faces read, but not fogged: they must stay visible.
#include "frame_block.glsl"
#include "lighting.glsl"

in vec3 v_world;
in vec3 v_normal;
flat in vec4 v_colour;

layout(location = 0) out vec4 out_colour;
layout(location = 1) out int out_id;

void main() {
    vec3 n = normalize(v_normal);
    float diffuse = 0.55 + 0.45 * max(dot(n, light_direction.xyz), 0.0);
    out_colour = vec4(v_colour.rgb * diffuse, v_colour.a);
    out_id = 0;
}

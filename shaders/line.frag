#version 330 core
// Unlit lines, tinted by the water in front of them when u_through_water is set.
#include "frame_block.glsl"
#include "lighting.glsl"

uniform vec4 u_colour;
uniform bool u_through_water;

in vec3 v_world;

layout(location = 0) out vec4 out_colour;
layout(location = 1) out int out_id;

void main() {
    vec3 colour = u_through_water ? through_water(u_colour.rgb, v_world) : u_colour.rgb;
    out_colour = vec4(colour, u_colour.a);
    out_id = 0;
}

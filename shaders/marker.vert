#version 330 core
// Marker cubes, instanced: one unit cube scaled by u_size and moved to each in_offset.
#include "frame_block.glsl"

in vec3 in_position;
in vec3 in_normal;
in vec3 in_offset;
in vec4 in_colour;

uniform float u_size;  // edge length in metres

out vec3 v_world;
out vec3 v_normal;
flat out vec4 v_colour;

void main() {
    v_world = in_offset + u_size * in_position;
    v_normal = in_normal;
    v_colour = in_colour;
    gl_Position = view_projection * vec4(v_world, 1.0);
}

#version 330 core
// The tank's inner surfaces (floor, walls, water surface), in world coordinates.
#include "frame_block.glsl"

in vec3 in_position;
in vec3 in_normal;

out vec3 v_world;
out vec3 v_normal;

void main() {
    v_world = in_position;
    v_normal = in_normal;
    gl_Position = view_projection * vec4(in_position, 1.0);
}

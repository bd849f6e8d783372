#version 330 core
// The water surface seen from below: the tank's top on a grid facing down (culled from
// above), fogged per vertex like the walls.
#include "frame_block.glsl"
#include "lighting.glsl"

in vec3 in_position;

out vec3 v_world;
out vec4 v_water;

void main() {
    v_world = in_position;
    v_water = water_view(in_position);
    gl_Position = view_projection * vec4(in_position, 1.0);
}

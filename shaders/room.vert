#version 330 core
// The room round the tank: static and outside the water, its light baked into the vertex
// colours (aquarium/render/scenery/room.py).
#include "frame_block.glsl"

in vec3 in_position;
in vec3 in_colour;  // lit colour

out vec3 v_colour;

void main() {
    v_colour = in_colour;
    gl_Position = view_projection * vec4(in_position, 1.0);
}

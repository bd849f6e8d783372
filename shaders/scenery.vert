#version 330 core
// Rocks, driftwood and the air stone: lit and seen through the water per vertex, like the
// tank's walls (per-pixel work is what a software rasteriser pays most for).
#include "frame_block.glsl"
#include "lighting.glsl"

in vec3 in_position;
in vec3 in_normal;
in vec3 in_colour;  // albedo

out vec3 v_colour;

void main() {
    // Wet stone and wood: a faint, broad highlight.
    vec3 lit = shade(in_position, normalize(in_normal), in_colour, 0.08, 10.0);
    v_colour = through_water(lit, in_position);
    gl_Position = view_projection * vec4(in_position, 1.0);
}

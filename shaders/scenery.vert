#version 330 core
// Rocks, driftwood and the air stone: lit and seen through the water per vertex, like the
// tank's walls (per-pixel work is what a software rasteriser pays most for).
#include "frame_block.glsl"
#include "lighting.glsl"
#include "caustics.glsl"

in vec3 in_position;
in vec3 in_normal;
in vec3 in_colour;  // albedo

out vec3 v_colour;

void main() {
    // Wet stone and wood: a faint, broad highlight; caustics play over them (per vertex).
    vec3 multiply;
    vec3 add;
    light_terms_caustic(normalize(in_normal), towards_camera(in_position), 0.08, 10.0,
                        caustic_light_vertex(in_position), multiply, add);
    vec3 lit = (in_colour * multiply + add) * depth_light(in_position);
    v_colour = through_water(lit, in_position);
    gl_Position = view_projection * vec4(in_position, 1.0);
}

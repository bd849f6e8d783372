#version 330 core
// The tank's inner surfaces on a fine grid, lit and fogged per vertex: light and water vary
// smoothly across a wall, and per-pixel work is what a software rasteriser pays most for.
// With CAUSTICS (the floor), the direct light's share of it goes along, for the fragment
// shader to focus into caustics.
#include "frame_block.glsl"
#include "lighting.glsl"

#define SURFACE_FLOOR 0
#define SURFACE_WALL 1

uniform int u_surface;

in vec3 in_position;
in vec3 in_normal;

out vec3 v_world;
out vec3 v_lit;        // what multiplies the albedo (floor) or the lit colour itself (walls)
out vec4 v_water;      // see water_view: rgb added in front, a transmitted
#if defined(CAUSTICS)
out float v_direct_share;  // the share of the floor's light that comes straight from the light
#endif

void main() {
    v_world = in_position;
    vec3 n = in_normal;
    if (u_surface == SURFACE_FLOOR) {
        v_lit = shade(in_position, n, vec3(1.0), 0.0, 1.0);
#if defined(CAUSTICS)
        v_direct_share = direct_share(n);
#endif
    } else {
        // Aquarium backgrounds are painted dark; a gradient hints at the light from above.
        float height = clamp((in_position.y - tank_lower.y) / (tank_upper.y - tank_lower.y), 0.0, 1.0);
        vec3 albedo = mix(vec3(0.035, 0.075, 0.085), vec3(0.10, 0.20, 0.21), height * height);
        v_lit = shade(in_position, n, albedo, 0.0, 1.0);
#if defined(CAUSTICS)
        v_direct_share = 0.0;
#endif
    }
    v_water = water_view(in_position);
    gl_Position = view_projection * vec4(in_position, 1.0);
}

#version 330 core
// Floor (gravel texture), back and side walls (a dark painted background), and the water
// surface (a faint translucent sheen), all seen through the water.
#include "frame_block.glsl"
#include "lighting.glsl"

#define SURFACE_FLOOR 0
#define SURFACE_WALL 1
#define SURFACE_WATER 2

uniform int u_surface;
uniform sampler2D u_gravel;
uniform float u_gravel_tile;  // metres of floor one texture repeat covers

in vec3 v_world;
in vec3 v_normal;

layout(location = 0) out vec4 out_colour;
layout(location = 1) out int out_id;

void main() {
    vec3 n = normalize(v_normal);
    vec3 colour;
    float alpha = 1.0;
    if (u_surface == SURFACE_FLOOR) {
        vec3 albedo = texture(u_gravel, v_world.xz / u_gravel_tile).rgb;
        colour = shade(v_world, n, albedo, 0.0, 1.0);
    } else if (u_surface == SURFACE_WALL) {
        // Aquarium backgrounds are painted dark; a gradient hints at the light from above.
        float height = clamp((v_world.y - tank_lower.y) / (tank_upper.y - tank_lower.y), 0.0, 1.0);
        vec3 albedo = mix(vec3(0.035, 0.075, 0.085), vec3(0.10, 0.20, 0.21), height * height);
        colour = shade(v_world, n, albedo, 0.02, 8.0);
    } else {
        vec3 v = towards_camera(v_world);
        float facing = abs(dot(v, n));
        float fresnel = 0.04 + 0.96 * pow(1.0 - facing, 5.0);
        vec3 h = normalize(light_direction.xyz + v);
        float glint = pow(max(abs(dot(n, h)), 0.0), 80.0);
        colour = mix(water_colour.rgb * 1.6, vec3(0.85, 0.93, 0.95), fresnel) + glint;
        alpha = clamp(0.10 + 0.5 * fresnel + glint, 0.0, 0.8);
        out_colour = vec4(colour, alpha);
        out_id = 0;
        return;
    }
    out_colour = vec4(through_water(colour, v_world), alpha);
    out_id = 0;
}

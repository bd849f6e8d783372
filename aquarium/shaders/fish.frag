#version 330 core
// Fish skin: the fish's pattern (in surface parameters u, v), lit with diffuse, a wet
// highlight and a faint rim; fins lighter and translucent, lit from either side.
#include "frame_block.glsl"
#include "lighting.glsl"

uniform sampler2DArray u_patterns;
uniform bool u_fins;  // this draw is the fins' pass (blended) rather than the bodies'

in vec3 v_world;
in vec3 v_normal;
in vec2 v_uv;
flat in int v_fish;
flat in float v_part;
flat in vec4 v_material;
flat in vec4 v_fin;
flat in vec3 v_tint;

layout(location = 0) out vec4 out_colour;
layout(location = 1) out int out_id;

void main() {
    vec3 n = normalize(v_normal);
    vec3 colour;
    float alpha = 1.0;
    if (!u_fins) {
        // Mirroring swaps the flanks: v -> 1/2 - v keeps the back (1/4) and the belly (3/4).
        float v = v_material.y > 0.5 ? 0.5 - v_uv.y : v_uv.y;
        vec3 albedo = texture(u_patterns, vec3(v_uv.x, v, v_material.x)).rgb * v_tint;
        colour = shade(v_world, n, albedo, v_material.z, v_material.w);
        // A little light wraps round the silhouette (scattering in the water and the skin),
        // which separates the fish from a dark background without outlining it.
        float rim = pow(1.0 - abs(dot(n, towards_camera(v_world))), 3.0);
        colour += 0.10 * rim * ambient_top.rgb * depth_light(v_world);
    } else {
        // Fins are thin: light comes through them, so both faces are lit by |n.l|. Rays darken
        // towards the fin's edge a little (uv.y runs base -> tip).
        vec3 l = light_direction.xyz;
        float through = abs(dot(n, l));
        vec3 ambient = mix(ambient_bottom.rgb, ambient_top.rgb, 0.5 + 0.5 * n.y);
        vec3 albedo = v_fin.rgb * v_tint * (1.0 - 0.15 * v_uv.y);
        colour = albedo * (ambient + 0.8 * through * light_colour.rgb) * depth_light(v_world);
        alpha = v_fin.a;
    }
    out_colour = vec4(through_water(colour, v_world), alpha);
    out_id = v_fish + 1;
}

#version 330 core
// Fish skin: the fish's pattern (in surface parameters u, v), lit with diffuse, a wet
// highlight and a faint rim; with FINS defined, the fins: lighter and translucent, lit from
// either side, drawn once for both faces (the normal turns to the side in view).
#include "frame_block.glsl"
#include "lighting.glsl"

uniform sampler2DArray u_patterns;

in vec3 v_normal;
in vec3 v_to_camera;
in vec2 v_uv;
in vec4 v_water;
in float v_light;
flat in int v_fish;
flat in vec4 v_material;
flat in vec4 v_fin_colour;
flat in vec3 v_tint;

layout(location = 0) out vec4 out_colour;
layout(location = 1) out int out_id;

void main() {
    vec3 n = normalize(v_normal);
#ifndef FINS
    vec3 v = normalize(v_to_camera);
    // Mirroring swaps the flanks: v -> 1/2 - v keeps the back (1/4) and the belly (3/4).
    float around = v_material.y > 0.5 ? 0.5 - v_uv.y : v_uv.y;
    vec3 albedo = texture(u_patterns, vec3(v_uv.x, around, v_material.x)).rgb * v_tint;
    vec3 colour = shade_towards(n, v, albedo, v_material.z, v_material.w);
    // A little light wraps round the silhouette (scattering in the water and the skin),
    // which separates the fish from a dark background without outlining it.
    float edge = 1.0 - abs(dot(n, v));
    colour += 0.10 * edge * edge * edge * ambient_top.rgb;
    float alpha = 1.0;
#else
    n = gl_FrontFacing ? n : -n;
    // Fins are thin: light comes through them, so both faces are lit by |n.l|. Rays darken
    // towards the fin's edge a little (uv.y runs base -> tip).
    float through = abs(dot(n, light_direction.xyz));
    vec3 ambient = mix(ambient_bottom.rgb, ambient_top.rgb, 0.5 + 0.5 * n.y);
    vec3 albedo = v_fin_colour.rgb * v_tint * (1.0 - 0.15 * v_uv.y);
    vec3 colour = albedo * (ambient + 0.8 * through * light_colour.rgb);
    float alpha = v_fin_colour.a;
#endif
    out_colour = vec4(v_water.rgb + v_water.a * (colour * v_light), alpha);
    out_id = v_fish + 1;
}

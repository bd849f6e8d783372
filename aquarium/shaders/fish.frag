#version 330 core
// Fish skin: the fish's pattern (in surface parameters u, v), lit with diffuse, a wet
// highlight and a faint rim (per pixel, or with VERTEX_LIT interpolated from the vertices);
// with FINS defined, the fins: lighter and translucent, lit from either side, drawn once for
// both faces (the normal turns to the side in view).
#include "frame_block.glsl"
#include "lighting.glsl"

uniform sampler2DArray u_patterns;

#ifdef VERTEX_LIT
in vec3 v_multiply;
in vec3 v_add;
#else
in vec3 v_normal;
in vec3 v_to_camera;
#endif
in vec2 v_uv;
in vec4 v_water;
in float v_light;
flat in int v_fish;
flat in vec4 v_material;
flat in vec4 v_fin_colour;
flat in vec3 v_tint;

layout(location = 0) out vec4 out_colour;
layout(location = 1) out int out_id;

vec3 skin_albedo() {
    // Mirroring swaps the flanks: v -> 1/2 - v keeps the back (1/4) and the belly (3/4).
    float around = v_material.y > 0.5 ? 0.5 - v_uv.y : v_uv.y;
    return texture(u_patterns, vec3(v_uv.x, around, v_material.x)).rgb * v_tint;
}

void main() {
#if defined(VERTEX_LIT)
    vec3 colour = skin_albedo() * v_multiply + v_add;
    float alpha = 1.0;
#elif !defined(FINS)
    vec3 n = normalize(v_normal);
    vec3 v = normalize(v_to_camera);
    vec3 colour = shade_towards(n, v, skin_albedo(), v_material.z, v_material.w) + rim_light(n, v);
    float alpha = 1.0;
#else
    vec3 n = normalize(v_normal);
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

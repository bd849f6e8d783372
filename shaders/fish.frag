#version 330 core
// Fish skin: the fish's pattern (in surface parameters u, v), lit with diffuse, a wet
// highlight and a faint rim, per pixel or (VERTEX_LIT) folded per vertex; with FINS defined,
// the fins, lit per vertex and translucent (fish_vertex.glsl says what is done where); with
// SELECTION_HALO, the selected fish's halo in one colour.
#include "frame_block.glsl"
#include "lighting.glsl"

#if defined(FINS)
in vec3 v_colour;
flat in float v_opacity;
#if defined(FIN_DETAIL)
in vec2 v_fin_uv;
// Rays per unit of the fin's base parameter: a carp's fins carry some 10-18.
const float FIN_RAYS = 12.0;
#endif
#else
uniform sampler2DArray u_patterns;
in vec3 v_pattern;
#if defined(VERTEX_LIT)
in vec3 v_multiply;
in vec3 v_add;
#else
in vec3 v_normal;
in vec3 v_to_camera;
in vec4 v_water;
flat in vec3 v_tint;
flat in vec2 v_highlight;
#endif
#endif
flat in int v_fish;
#if defined(SELECTION_HALO)
uniform vec4 u_halo_colour;
#endif

layout(location = 0) out vec4 out_colour;
layout(location = 1) out int out_id;

void main() {
#if defined(SELECTION_HALO)
    out_colour = u_halo_colour;  // flat: a mark of the user's choice, not part of the scene
#elif defined(FINS) && defined(FIN_DETAIL)
    // Rays run from the base to the outer edge (constant u); between them the membrane is
    // thinner, so clearer. The membrane thins out towards its free edge and its ends, so the
    // fin fades there instead of ending in a hard outline.
    float ray = pow(abs(cos(3.14159265 * FIN_RAYS * v_fin_uv.x)), 4.0);
    float edge = (1.0 - smoothstep(0.62, 1.0, v_fin_uv.y))
        * smoothstep(0.0, 0.05, v_fin_uv.x) * smoothstep(0.0, 0.05, 1.0 - v_fin_uv.x);
    float membrane = 0.8 + 0.4 * ray;
    out_colour = vec4(v_colour * (0.85 + 0.3 * ray), min(v_opacity * edge * membrane, 1.0));
#elif defined(FINS)
    out_colour = vec4(v_colour, v_opacity);
#elif defined(VERTEX_LIT)
    out_colour = vec4(texture(u_patterns, v_pattern).rgb * v_multiply + v_add, 1.0);
#else
    vec3 n = normalize(v_normal);
    vec3 v = normalize(v_to_camera);
    vec3 albedo = texture(u_patterns, v_pattern).rgb * v_tint;
    vec3 colour = shade_towards(n, v, albedo, v_highlight.x, v_highlight.y) + rim_light(n, v);
    out_colour = vec4(v_water.rgb + v_water.a * colour, 1.0);
#endif
    out_id = v_fish + 1;
}

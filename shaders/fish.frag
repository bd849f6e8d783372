#version 330 core
// Fish skin: the fish's pattern (in surface parameters u, v), lit with diffuse, a wet
// highlight and a faint rim, per pixel or (VERTEX_LIT) folded per vertex; with FINS defined,
// the fins, lit per vertex and translucent (fish_vertex.glsl says what is done where).
#include "frame_block.glsl"
#include "lighting.glsl"

#if defined(FINS)
in vec3 v_colour;
flat in float v_opacity;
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

layout(location = 0) out vec4 out_colour;
layout(location = 1) out int out_id;

void main() {
#if defined(FINS)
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

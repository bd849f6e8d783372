#version 330 core
// The fish, instanced: every vertex is a fixed combination of 12 points of its fish's NURBS
// control net (exact surface evaluation, DESIGN.md), and so are its two surface tangents.
// The nets of all fish are one float texture, a row per fish; per-fish looks are another.
#include "frame_block.glsl"

uniform sampler2D u_nets;       // RGB32F, texel (control point, fish): world position, metres
uniform sampler2D u_fish_info;  // RGBA32F, texels (0..2, fish), see appearance.info_rows

in ivec4 in_index0;
in ivec4 in_index1;
in ivec4 in_index2;
in vec4 in_weight0;
in vec4 in_weight1;
in vec4 in_weight2;
in vec4 in_du0;
in vec4 in_du1;
in vec4 in_du2;
in vec4 in_dv0;
in vec4 in_dv1;
in vec4 in_dv2;
in vec3 in_uv_part;
in int in_fish;

out vec3 v_world;
out vec3 v_normal;
out vec2 v_uv;
flat out int v_fish;
flat out float v_part;
flat out vec4 v_material;  // pattern layer, mirrored, specular, shininess
flat out vec4 v_fin;       // fin rgb, opacity
flat out vec3 v_tint;

vec3 position = vec3(0.0);
vec3 tangent_u = vec3(0.0);
vec3 tangent_v = vec3(0.0);

void accumulate(ivec4 index, vec4 w, vec4 wu, vec4 wv) {
    for (int k = 0; k < 4; ++k) {
        vec3 p = texelFetch(u_nets, ivec2(index[k], in_fish), 0).xyz;
        position += w[k] * p;
        tangent_u += wu[k] * p;
        tangent_v += wv[k] * p;
    }
}

void main() {
    accumulate(in_index0, in_weight0, in_du0, in_dv0);
    accumulate(in_index1, in_weight1, in_du1, in_dv1);
    accumulate(in_index2, in_weight2, in_du2, in_dv2);
    vec3 n = cross(tangent_u, tangent_v);
    // The body model keeps both tangents non-zero at the poles; this only guards a degenerate
    // pose (e.g. a zero-length fish) against a NaN normal.
    float len2 = dot(n, n);
    v_normal = len2 > 1e-30 ? n * inversesqrt(len2) : vec3(0.0, 1.0, 0.0);
    v_world = position;
    v_uv = in_uv_part.xy;
    v_part = in_uv_part.z;
    v_fish = in_fish;
    v_material = texelFetch(u_fish_info, ivec2(0, in_fish), 0);
    v_fin = texelFetch(u_fish_info, ivec2(1, in_fish), 0);
    v_tint = texelFetch(u_fish_info, ivec2(2, in_fish), 0).rgb;
    gl_Position = view_projection * vec4(position, 1.0);
}

#version 330 core
// Fins, instanced: every vertex and its two in-plane tangents are fixed combinations of 6
// rows of its fish's ring frames (two rings; aquarium.body.fins, aquarium.render.fish_geometry).
#include "frame_block.glsl"
#include "lighting.glsl"
#include "caustics.glsl"
#include "fish_vertex.glsl"

in ivec3 in_index0;
in ivec3 in_index1;
in vec3 in_weight0;
in vec3 in_weight1;
in vec3 in_du0;
in vec3 in_du1;
in vec3 in_dv0;
in vec3 in_dv1;
in vec2 in_uv;

vec3 position = vec3(0.0);
vec3 tangent_u = vec3(0.0);
vec3 tangent_v = vec3(0.0);

void accumulate(ivec3 index, vec3 w, vec3 wu, vec3 wv) {
    for (int k = 0; k < 3; ++k) {
        vec3 p = frame_row(index[k]);
        position += w[k] * p;
        tangent_u += wu[k] * p;
        tangent_v += wv[k] * p;
    }
}

void main() {
    accumulate(in_index0, in_weight0, in_du0, in_dv0);
    accumulate(in_index1, in_weight1, in_du1, in_dv1);
    emit_vertex(position, tangent_u, tangent_v, in_uv);
}

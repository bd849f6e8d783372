#version 330 core
// Fish bodies, instanced. The surface is a tensor-product NURBS whose rational weights are the
// same on every ring, so its basis factors, R_ij(u, v) = N_i(u) m_j(v) (aquarium.body.mesh,
// SeparableBody): per ring the three points around are summed once with m and once with m',
// and the four ring sums give the position and both tangents. Exact surface evaluation.
#include "frame_block.glsl"
#include "lighting.glsl"
#include "fish_vertex.glsl"

in ivec2 in_ring_point;  // first ring, first point on it (the next ones modulo RING_POINTS)
in vec4 in_along;        // N(u) of the four rings
in vec4 in_along_du;     // N'(u)
in vec4 in_along_dv;     // what S_v takes along (N(u); N'(u) at the poles)
in vec3 in_around;       // m(v) of the three ring points
in vec3 in_around_dv;    // what S_v takes around (m'(v); m a quarter-turn on at the poles)
in vec2 in_uv;

void main() {
    vec3 position = vec3(0.0);
    vec3 tangent_u = vec3(0.0);
    vec3 tangent_v = vec3(0.0);
    int j0 = in_ring_point.y;
    int j1 = (j0 + 1) % RING_POINTS;
    int j2 = (j0 + 2) % RING_POINTS;
    for (int i = 0; i < 4; ++i) {
        int ring = (in_ring_point.x + i) * RING_POINTS;
        vec3 p0 = net_point(ring + j0);
        vec3 p1 = net_point(ring + j1);
        vec3 p2 = net_point(ring + j2);
        vec3 around = in_around.x * p0 + in_around.y * p1 + in_around.z * p2;
        vec3 around_dv = in_around_dv.x * p0 + in_around_dv.y * p1 + in_around_dv.z * p2;
        position += in_along[i] * around;
        tangent_u += in_along_du[i] * around;
        tangent_v += in_along_dv[i] * around_dv;
    }
    emit_vertex(position, tangent_u, tangent_v, in_uv);
}

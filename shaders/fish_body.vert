#version 330 core
// Fish bodies, instanced. The surface is a tensor-product NURBS whose rational weights are the
// same on every ring, so its basis factors, R_ij(u, v) = N_i(u) m_j(v) (aquarium.body.mesh,
// SeparableBody); each ring point is a fixed combination of its ring's frame (centre, left,
// up), so per ring the frame's three rows are summed once for the point around and once for
// S_v (aquarium.render.fish_geometry), and the four ring sums give the position and both
// tangents. Exact surface evaluation.
#include "frame_block.glsl"
#include "lighting.glsl"
#include "caustics.glsl"
#include "fish_vertex.glsl"

in int in_ring;          // the first of the four rings
in vec4 in_along;        // N(u) of the four rings
in vec4 in_along_du;     // N'(u)
in vec4 in_along_dv;     // what S_v takes along (N(u); N'(u) at the poles)
in vec3 in_around;       // the point around v over the ring's centre, left and up rows
in vec3 in_around_dv;    // what S_v takes around, likewise (m' v; m a quarter-turn on at poles)
in vec2 in_uv;

#if defined(SELECTION_HALO)
// The selected fish's halo: the same surface pushed out along its normals by u_halo_m metres,
// only its far side drawn (front faces culled), so it shows as a rim just outside the body.
uniform float u_halo_m;
#endif

void main() {
    vec3 position = vec3(0.0);
    vec3 tangent_u = vec3(0.0);
    vec3 tangent_v = vec3(0.0);
    for (int i = 0; i < 4; ++i) {
        int row = (in_ring + i) * 3;
        vec3 centre = frame_row(row);
        vec3 left = frame_row(row + 1);
        vec3 up = frame_row(row + 2);
        vec3 around = in_around.x * centre + in_around.y * left + in_around.z * up;
        vec3 around_dv = in_around_dv.x * centre + in_around_dv.y * left + in_around_dv.z * up;
        position += in_along[i] * around;
        tangent_u += in_along_du[i] * around;
        tangent_v += in_along_dv[i] * around_dv;
    }
#if defined(SELECTION_HALO)
    vec3 n = cross(tangent_u, tangent_v);
    n = dot(n, n) > 1e-30 ? normalize(n) : vec3(0.0, 1.0, 0.0);
    gl_Position = view_projection * vec4(position + u_halo_m * n, 1.0);
    v_fish = in_fish;
#else
    emit_vertex(position, tangent_u, tangent_v, in_uv);
#endif
}

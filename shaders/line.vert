#version 330 core
// Lines in world space (glass edges, trails), pulled slightly towards the camera so that an
// edge lying on a wall is not hidden by it (the depth test would tie).
#include "frame_block.glsl"

in vec3 in_position;

uniform float u_depth_bias;  // in NDC depth units

out vec3 v_world;

void main() {
    v_world = in_position;
    vec4 clip = view_projection * vec4(in_position, 1.0);
    clip.z -= u_depth_bias * clip.w;
    gl_Position = clip;
}

#version 330 core
// The shadow darkens what is under it (blended with ZERO, ONE_MINUS_SRC_ALPHA).
in vec2 v_corner;
flat in float v_darkness;

layout(location = 0) out vec4 out_colour;
layout(location = 1) out int out_id;

void main() {
    float r2 = dot(v_corner, v_corner);
    float fall = max(1.0 - r2, 0.0);
    out_colour = vec4(0.0, 0.0, 0.0, v_darkness * fall * fall);
    out_id = 0;
}

#version 330 core
// A shaft's light, added: brightest under the surface, fading towards the floor and softly
// to both edges.
#include "frame_block.glsl"

uniform float u_strength;

in vec2 v_corner;
in float v_transmitted;
flat in float v_flicker;

layout(location = 0) out vec4 out_colour;
layout(location = 1) out int out_id;

void main() {
    float across = 1.0 - v_corner.y * v_corner.y;
    float along = (1.0 - v_corner.x) * smoothstep(0.0, 0.08, v_corner.x);
    float light = u_strength * v_flicker * across * across * along * v_transmitted;
    out_colour = vec4(light * light_colour.rgb, 1.0);
    out_id = 0;
}

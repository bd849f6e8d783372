#version 330 core
// Under water the surface is a window and a mirror: within Snell's window (rays less than
// ~48.6 degrees from the vertical) the bright room above shows through; beyond it the surface
// reflects the water wholly (total internal reflection). Ripples (the caustic texture's
// first layer, drifting) brighten and darken it.
#include "frame_block.glsl"
#include "caustics.glsl"

in vec3 v_world;
in vec4 v_water;

layout(location = 0) out vec4 out_colour;
layout(location = 1) out int out_id;

const float SNELL_WINDOW_COS = 0.661;  // cos(asin(1 / 1.333))

void main() {
    vec3 ray = camera.w > 0.5 ? normalize(v_world - camera.xyz) : camera.xyz;
    vec2 uv = v_world.xz * caustic_a.x + caustic_a.yz;
    float ripple = texture(u_caustics, uv).r;
    vec3 sky = vec3(0.55, 0.68, 0.72) * (0.75 + 0.6 * ripple);
    vec3 mirrored = water_colour.rgb * (0.9 + 0.7 * ripple);
    float window = smoothstep(SNELL_WINDOW_COS - 0.04, SNELL_WINDOW_COS + 0.04, ray.y);
    out_colour = vec4(v_water.rgb + v_water.a * mix(mirrored, sky, window), 1.0);
    out_id = 0;
}

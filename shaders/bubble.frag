#version 330 core
// A bubble: a thin bright rim, a clear middle and a highlight towards the light; (MOTES) a
// soft speck lit from above. Blended, seen through the water in front.
#include "frame_block.glsl"

in vec2 v_corner;
flat in vec4 v_water;
flat in float v_fade;

layout(location = 0) out vec4 out_colour;
layout(location = 1) out int out_id;

void main() {
    float r2 = dot(v_corner, v_corner);
    if (r2 > 1.0) {
        discard;
    }
#if defined(MOTES)
    float alpha = 0.45 * (1.0 - r2);
    vec3 colour = 0.55 * light_colour.rgb + 0.5 * ambient_top.rgb;
#else
    float r = sqrt(r2);
    float rim = smoothstep(0.55, 0.95, r) * (1.0 - smoothstep(0.95, 1.0, r));
    vec2 spot = v_corner - vec2(-0.35, 0.4);
    float highlight = exp(-dot(spot, spot) * 18.0);
    float alpha = (0.12 + 0.65 * rim + 0.8 * highlight) * v_fade;
    vec3 colour = mix(ambient_top.rgb * 1.6, light_colour.rgb, clamp(highlight + 0.4 * rim, 0.0, 1.0));
#endif
    out_colour = vec4(v_water.rgb + v_water.a * colour, alpha);
    out_id = 0;
}

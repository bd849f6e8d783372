#version 330 core
// Bubbles rising from the air stone and (MOTES) specks drifting in the water: instanced
// billboards whose positions are functions of the clock and of each instance's constants,
// so nothing is uploaded per frame (aquarium.render.water.bubbles makes the constants).
#include "frame_block.glsl"
#include "lighting.glsl"

in vec2 in_corner;       // the quad's corner, -1..1
// Bubbles: x phase of the rise (0..1), y rise speed (m/s), z wobble (m), w radius (m).
// Motes: xyz where the mote floats (m), w radius (m).
in vec4 in_motion;
// Bubbles: x wobble frequency (rad/s), y its phase, zw the stream's spread at the top (m).
// Motes: xyz drift phases, w sinking speed (m/s).
in vec4 in_wobble;

uniform vec3 u_source;          // bubbles: the air stone's outlet (m)
uniform vec2 u_clip_per_metre;  // billboard size: clip-space units per metre (x, y)

out vec2 v_corner;
flat out vec4 v_water;          // water_view at the centre
flat out float v_fade;          // 0..1: bubbles vanish at the surface

void main() {
    float height = tank_upper.y - tank_lower.y;
#if defined(MOTES)
    vec3 drift = 0.012 * vec3(sin(0.21 * time_s + in_wobble.x), sin(0.17 * time_s + in_wobble.y),
                              cos(0.19 * time_s + in_wobble.z));
    vec3 centre = in_motion.xyz + drift;
    // Motes sink slowly and come back at the top: a loop through the water column.
    centre.y = tank_lower.y + mod(centre.y - in_wobble.w * time_s - tank_lower.y, height);
    float radius = in_motion.w;
    v_fade = 1.0;
#else
    float rise = tank_upper.y - u_source.y;
    float along = fract(in_motion.x + time_s * in_motion.y / rise);
    float swing = in_wobble.x * time_s + in_wobble.y;
    vec3 centre = u_source + vec3(in_wobble.z * along + in_motion.z * sin(swing),
                                  along * rise,
                                  in_wobble.w * along + in_motion.z * cos(1.3 * swing));
    // Bubbles grow a little as the pressure drops on the way up.
    float radius = in_motion.w * (1.0 + 0.3 * along);
    v_fade = 1.0 - smoothstep(0.94, 1.0, along);
#endif
    v_corner = in_corner;
    vec4 water = water_view(centre);
    v_water = vec4(water.rgb, water.a * depth_light(centre));
    vec4 clip = view_projection * vec4(centre, 1.0);
    clip.xy += in_corner * radius * u_clip_per_metre;
    gl_Position = clip;
}

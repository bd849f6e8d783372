#version 330 core
// Light shafts: soft bands from the water surface down along the light to the floor, each a
// quad turned about its own axis to face the camera (aquarium.render.water.shafts).
#include "frame_block.glsl"
#include "lighting.glsl"

in vec2 in_corner;     // x along the shaft 0 (surface) .. 1 (floor), y across -1..1
in vec4 in_shaft;      // xy where it leaves the surface (x, z m), z half-width (m), w phase

out vec2 v_corner;
out float v_transmitted;  // the water's Beer-Lambert in front of the point
flat out float v_flicker;

void main() {
    vec3 down = -light_direction.xyz;  // the way the light travels
    float height = tank_upper.y - tank_lower.y;
    // The surface's slow swell sways the shafts a little and makes them breathe.
    float sway = 0.015 * sin(0.23 * time_s + in_shaft.w);
    vec3 top = vec3(in_shaft.x + sway, tank_upper.y, in_shaft.y + 0.6 * sway);
    float length_m = height / max(-down.y, 0.2);
    vec3 middle = top + 0.5 * length_m * down;
    vec3 to_camera = camera.w > 0.5 ? camera.xyz - middle : -camera.xyz;
    vec3 side = cross(down, to_camera);
    side = dot(side, side) > 1e-12 ? normalize(side) : vec3(1.0, 0.0, 0.0);
    // Wider at the floor: the light spreads a little on the way down.
    float half_width = in_shaft.z * (1.0 + 0.6 * in_corner.x);
    vec3 p = top + in_corner.x * length_m * down + in_corner.y * half_width * side;
    v_corner = in_corner;
    v_transmitted = water_view(p).a;
    v_flicker = 0.75 + 0.25 * sin(0.9 * time_s + 2.0 * in_shaft.w)
        * sin(0.37 * time_s + in_shaft.w);
    gl_Position = view_projection * vec4(p, 1.0);
}

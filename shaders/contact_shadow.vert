#version 330 core
// A soft shadow on the floor under each fish, instanced from the ring frames already uploaded
// for the bodies (fish_vertex.glsl's texture): an ellipse from the snout's ring to the last
// ring, as wide as the widest ring, cast along the light onto the floor, blurred and faded
// with the fish's height above it.
#include "frame_block.glsl"

uniform sampler2D u_frames;
uniform int u_last_ring;     // the ring at the base of the tail
uniform int u_widest_ring;   // the ring whose half-width is the body's

in vec2 in_corner;           // -1..1
in int in_fish;              // the fish's row in u_frames

out vec2 v_corner;
flat out float v_darkness;

vec3 frame_row(int row) {
    return texelFetch(u_frames, ivec2(row, in_fish), 0).xyz;
}

void main() {
    vec3 snout = frame_row(0);
    vec3 tail = frame_row(3 * u_last_ring);
    float half_width = length(frame_row(3 * u_widest_ring + 1));
    vec3 middle = 0.5 * (snout + tail);
    float height = max(middle.y - tank_lower.y, 0.0);
    vec3 l = light_direction.xyz;
    vec2 at = middle.xz - l.xz * (height / max(l.y, 0.2));
    vec2 axis = tail.xz - snout.xz;
    float half_length = 0.5 * length(axis);
    axis = half_length > 1e-6 ? axis / (2.0 * half_length) : vec2(1.0, 0.0);
    vec2 side = vec2(-axis.y, axis.x);
    // A contact shadow: only a fish near the floor casts one, fading out by 0.6 body lengths
    // up. Farther up it would be faint and wide, and blended fill is what a software
    // rasteriser pays for, so the quad collapses to nothing (no pixels) there.
    float body = 2.0 * half_length;
    float contact = 1.0 - smoothstep(0.1 * body, 0.6 * body, height);
    if (contact <= 0.0) {
        v_corner = vec2(0.0);
        v_darkness = 0.0;
        gl_Position = vec4(2.0, 2.0, 2.0, 1.0);  // outside the clip volume
        return;
    }
    // The bright surface patch above is a broad light: the shadow blurs with height.
    float blur = 0.04 * body + 0.15 * height;
    float a = half_length + blur;
    float b = half_width + blur;
    // The same darkness spread over a larger blur: the sum stays, the peak falls.
    v_darkness = 0.5 * contact * (half_length * half_width) / (a * b);
    v_corner = in_corner;
    vec2 xz = at + in_corner.x * a * axis + in_corner.y * b * side;
    gl_Position = view_projection * vec4(xz.x, tank_lower.y + 0.0015, xz.y, 1.0);
}

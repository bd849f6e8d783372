#version 330 core
// Plant leaves: one ribbon template (along 0..1 base to tip, across -1..1), instanced per leaf
// and bent here by the current (time) and by the fish passing nearest the plants. The bounds
// of every bend are mirrored in aquarium/render/scenery/layout.py (Plants.reach): the bend
// grows with along^2, so no point moves further than the tip, and the tip's sway, push and
// lean are each bounded by the uniforms below.
#include "frame_block.glsl"
#include "lighting.glsl"
#include "caustics.glsl"

#define PUSHING_FISH 8

uniform float u_time;          // seconds
uniform float u_sway;          // m: tip sway along x of a 0.3 m leaf (a third of it along z)
uniform float u_push;          // m: the most a fish pushes a leaf's tip
uniform float u_push_radius;   // m: fish G within this distance of a leaf point push it
uniform vec4 u_fish[PUSHING_FISH];  // xyz G (m), w = 1 for a fish, 0 for an unused slot

in vec2 in_leaf;     // per vertex: along, across
in vec3 in_base;     // per leaf: where it leaves the gravel (m)
in vec4 in_shape;    // per leaf: height (m), width (m), sway phase (rad), facing (rad)
in vec2 in_lean;     // per leaf: the tip's horizontal offset at rest, x and z (m)
in vec3 in_colour;   // per leaf: albedo

out vec3 v_colour;

void main() {
    float along = in_leaf.x;
    float height = in_shape.x;
    float bend = along * along;
    float scale = height / 0.3;
    // The current: a slow wave up the leaf, a slower one across.
    float phase = in_shape.z;
    vec3 sway = vec3(sin(1.3 * u_time + phase - 2.0 * along),
                     0.0,
                     sin(0.8 * u_time + 1.7 * phase - 1.5 * along) / 3.0) * (u_sway * scale);
    vec3 rest = in_base + vec3(in_lean.x * bend, along * height, in_lean.y * bend);
    vec2 push = vec2(0.0);
    for (int i = 0; i < PUSHING_FISH; ++i) {
        vec3 d = rest - u_fish[i].xyz;
        float weight = u_fish[i].w * max(0.0, 1.0 - length(d) / u_push_radius);
        push += weight * normalize(d.xz + vec2(1e-6, 0.0));
    }
    push *= u_push / max(1.0, length(push));
    push.y = min(push.y, 0.0);  // fish are in front of the plants: leaves give way backwards
    vec3 centre = rest + bend * (sway + vec3(push.x, 0.0, push.y));

    // The ribbon's width is horizontal, across the leaf's facing; it narrows to the tip.
    float facing = in_shape.w;
    vec3 across = vec3(cos(facing), 0.0, sin(facing));
    float half_width = 0.5 * in_shape.y * (1.0 - 0.85 * bend);
    vec3 p = centre + across * (in_leaf.y * half_width);
    // The glass holds the leaves in.
    p = clamp(p, tank_lower.xyz + 0.002, tank_upper.xyz - 0.002);

    // Up the leaf: d(centre)/d(along), from the rest curve and the bend.
    vec3 up = vec3(2.0 * along * in_lean.x, height, 2.0 * along * in_lean.y)
              + 2.0 * along * (sway + vec3(push.x, 0.0, push.y));
    vec3 n = normalize(cross(across, up));
    vec3 v = towards_camera(p);
    n = dot(n, v) < 0.0 ? -n : n;  // both sides of a leaf are seen
    vec3 albedo = in_colour * (0.75 + 0.4 * along);  // younger, lighter leaf towards the tip
    vec3 multiply;
    vec3 add;
    light_terms_caustic(n, v, 0.12, 16.0, caustic_light_vertex(p), multiply, add);
    vec3 lit = (albedo * multiply + add) * depth_light(p);
    // Light shining through the leaf from behind.
    lit += 0.30 * albedo * max(dot(-n, light_direction.xyz), 0.0) * light_colour.rgb * depth_light(p);
    v_colour = through_water(lit, p);
    gl_Position = view_projection * vec4(p, 1.0);
}

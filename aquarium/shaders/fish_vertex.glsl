// What both fish vertex shaders share: the per-instance inputs, the control-net texture and
// the outputs. A fish covers few pixels per vertex, and its light and water change slowly
// over the body, so the depth dimming and the water between fish and camera are computed per
// vertex (per-pixel work is what a software rasteriser pays most for); the normal and the
// view direction are interpolated and the highlight stays per pixel. With VERTEX_LIT defined
// (the levels for fish a few dozen pixels long) the lighting is done per vertex as well.
// Needs frame_block.glsl and lighting.glsl included first.

uniform sampler2D u_nets;  // RGBA32F (a unused), texel (control point, fish): world position, metres

in int in_fish;            // the fish's row in u_nets
in vec4 in_material;       // pattern layer, mirrored, specular, shininess
in vec4 in_fin_colour;     // fin rgb, opacity
in vec3 in_tint;           // multiplier on the pattern colours

#ifdef VERTEX_LIT
out vec3 v_multiply;       // light_terms: what multiplies the albedo
out vec3 v_add;            // and what adds to it (highlight, rim)
#else
out vec3 v_normal;         // outward, not normalised
out vec3 v_to_camera;      // towards the camera, not normalised
#endif
out vec2 v_uv;
out vec4 v_water;          // see water_view: rgb added in front, a transmitted
out float v_light;         // the light's dimming with depth
flat out int v_fish;
flat out vec4 v_material;
flat out vec4 v_fin_colour;
flat out vec3 v_tint;

vec3 net_point(int index) {
    return texelFetch(u_nets, ivec2(index, in_fish), 0).xyz;
}

void emit_vertex(vec3 position, vec3 tangent_u, vec3 tangent_v, vec2 uv) {
    vec3 n = cross(tangent_u, tangent_v);
    // The body model keeps both tangents non-zero at the poles; this only guards a degenerate
    // pose (e.g. a zero-length fish) against a NaN normal.
    n = dot(n, n) > 1e-30 ? n : vec3(0.0, 1.0, 0.0);
    vec3 to_camera = camera.w > 0.5 ? camera.xyz - position : -camera.xyz;
#ifdef VERTEX_LIT
    vec3 unit_n = normalize(n);
    vec3 v = normalize(to_camera);
    light_terms(unit_n, v, in_material.z, in_material.w, v_multiply, v_add);
    v_add += rim_light(unit_n, v);
#else
    v_normal = n;
    v_to_camera = to_camera;
#endif
    v_uv = uv;
    v_water = water_view(position);
    v_light = depth_light(position);
    v_fish = in_fish;
    v_material = in_material;
    v_fin_colour = in_fin_colour;
    v_tint = in_tint;
    gl_Position = view_projection * vec4(position, 1.0);
}

// What both fish vertex shaders share: the per-instance inputs, the ring-frame texture and
// the outputs. A fish covers few pixels per vertex, and its light and water change slowly
// over the body, so everything that does not need a pixel's own normal is done per vertex and
// folded into as few outputs as possible: on a software rasteriser each interpolated float
// costs set-up per triangle and work per pixel (docs/GL-NOTES.md).
//   - default (the levels for big fish): the normal and the view direction are interpolated,
//     the lighting and highlight are per pixel;
//   - VERTEX_LIT (fish a few dozen pixels long): the lighting is per vertex as well, folded
//     into "pattern colour * v_multiply + v_add";
//   - FINS: thin plates, lit per vertex from the side in view; the pixel gets v_colour
//     (FIN_DETAIL: and the fin's uv, for rays and soft edges).
// Needs frame_block.glsl, lighting.glsl and caustics.glsl included first. Caustics are
// sampled per vertex (a fish moves through them; the pattern's cells are larger than a
// fish's triangles at the levels that light per pixel).

// RGBA32F (a unused), texel (3 ring + row, fish): the fish's ring frames in the world,
// metres; rows are the ring's centre, scaled left and scaled up half-axes.
uniform sampler2D u_frames;

in int in_fish;            // the fish's row in u_frames
in vec4 in_material;       // pattern layer, mirrored, specular, shininess
in vec4 in_fin_colour;     // fin rgb, opacity
in vec3 in_tint;           // multiplier on the pattern colours

#if defined(FINS)
out vec3 v_colour;         // the fin's colour as seen, water included
flat out float v_opacity;
#if defined(FIN_DETAIL)
out vec2 v_fin_uv;         // along the fin's base 0..1, base (0) -> outer edge (1)
#endif
#else
out vec3 v_pattern;        // pattern texture coordinates: along, around (mirroring applied), layer
#if defined(VERTEX_LIT)
out vec3 v_multiply;       // seen colour = pattern colour * v_multiply + v_add
out vec3 v_add;
#else
out vec3 v_normal;         // outward, not normalised
out vec3 v_to_camera;      // towards the camera, not normalised
out vec4 v_water;          // rgb: water added in front; a: transmitted x the light's depth dimming
flat out vec3 v_tint;
flat out vec2 v_highlight; // specular, shininess
#endif
#endif
flat out int v_fish;

vec3 frame_row(int row) {
    return texelFetch(u_frames, ivec2(row, in_fish), 0).xyz;
}

void emit_vertex(vec3 position, vec3 tangent_u, vec3 tangent_v, vec2 uv) {
    vec3 n = cross(tangent_u, tangent_v);
    // The body model keeps both tangents non-zero at the poles; this only guards a degenerate
    // pose (e.g. a zero-length fish) against a NaN normal.
    n = dot(n, n) > 1e-30 ? n : vec3(0.0, 1.0, 0.0);
    vec3 to_camera = camera.w > 0.5 ? camera.xyz - position : -camera.xyz;
    vec4 water = water_view(position);
    float transmitted = water.a * depth_light(position);
    float caustic = caustic_light_vertex(position);
#if defined(FINS)
    // Fins are thin: light comes through them, so both faces are lit by |n.l|; the face in
    // view decides which way the ambient term looks. Rays darken towards the fin's edge a
    // little (uv.y runs base -> tip).
    vec3 unit_n = normalize(n);
    unit_n = dot(unit_n, to_camera) >= 0.0 ? unit_n : -unit_n;
    float through = abs(dot(unit_n, light_direction.xyz));
    vec3 ambient = ambient_light(unit_n);
    vec3 albedo = in_fin_colour.rgb * in_tint * (1.0 - 0.15 * uv.y);
    v_colour = water.rgb
        + transmitted * albedo * (ambient + 0.8 * through * caustic * light_colour.rgb);
    v_opacity = in_fin_colour.a;
#if defined(FIN_DETAIL)
    v_fin_uv = uv;
#endif
#else
    // Mirroring swaps the flanks: v -> 1/2 - v keeps the back (1/4) and the belly (3/4); it is
    // linear in v, so interpolating it is the same as mirroring per pixel.
    v_pattern = vec3(uv.x, in_material.y > 0.5 ? 0.5 - uv.y : uv.y, in_material.x);
#if defined(VERTEX_LIT)
    vec3 unit_n = normalize(n);
    vec3 v = normalize(to_camera);
    vec3 multiply;
    vec3 add;
    light_terms_caustic(unit_n, v, in_material.z, in_material.w, caustic, multiply, add);
    v_multiply = transmitted * multiply * in_tint;
    v_add = water.rgb + transmitted * (add + rim_light(unit_n, v));
#else
    v_normal = n;
    v_to_camera = to_camera;
    // Lit per pixel, the caustic scales the light by the direct light's share at the vertex
    // (exact there for the diffuse part: ambient + c * direct = (ambient + direct) * that).
    float focused = 1.0 + (caustic - 1.0) * direct_share(normalize(n));
    v_water = vec4(water.rgb, transmitted * focused);
    v_tint = in_tint;
    v_highlight = in_material.zw;
#endif
#endif
    v_fish = in_fish;
    // Cut at the glass and the floor (enabled by FishPass around its draws): the scheduler
    // keeps the body's centreline inside (aquarium.motion.glass_push), but the soft tail fin
    // reaches a quarter of a body length further and would show through the glass; cut, it
    // looks pressed against it. The surface does not cut: a fin may break it.
    gl_ClipDistance[0] = position.x - tank_lower.x;
    gl_ClipDistance[1] = tank_upper.x - position.x;
    gl_ClipDistance[2] = position.y - tank_lower.y;
    gl_ClipDistance[3] = position.z - tank_lower.z;
    gl_ClipDistance[4] = tank_upper.z - position.z;
    gl_Position = view_projection * vec4(position, 1.0);
}

// Caustics: the factor on direct light at a world point, from the one tileable caustic
// texture (aquarium.render.water.caustics, which has this function's CPU twin). Needs
// frame_block.glsl included first. A program that includes this binds u_caustics to
// CausticsTexture's unit.
//
// The point is traced back along the light to the surface, where the ripples are; there two
// layers of the pattern, of different scales, drift in different directions, and their
// product (mean 1 by the gain) moves and changes shape; the drift steps 15 times a second.
// Strength 0 gives exactly 1.

uniform sampler2D u_caustics;

// caustic_a / caustic_b: x = 1 / tile (1/m), yz = the layer's drift so far (texture units,
// stepped with the clock); a.w is the strength, b.w the gain.
void caustic_coordinates(vec3 p, out vec2 uv_a, out vec2 uv_b) {
    vec3 l = light_direction.xyz;
    vec2 at = p.xz + l.xz * ((tank_upper.y - p.y) / max(l.y, 0.2));
    uv_a = at * caustic_a.x + caustic_a.yz;
    uv_b = at * caustic_b.x + caustic_b.yz;
}

float caustic_factor(float a, float b) {
    return 1.0 + caustic_a.w * (caustic_b.w * a * b - 1.0);
}

// Per pixel.
float caustic_light(vec3 p) {
    vec2 uv_a;
    vec2 uv_b;
    caustic_coordinates(p, uv_a, uv_b);
    return caustic_factor(texture(u_caustics, uv_a).r, texture(u_caustics, uv_b).r);
}

// Per vertex (no derivatives there: the finest level).
float caustic_light_vertex(vec3 p) {
    vec2 uv_a;
    vec2 uv_b;
    caustic_coordinates(p, uv_a, uv_b);
    return caustic_factor(textureLod(u_caustics, uv_a, 0.0).r,
                          textureLod(u_caustics, uv_b, 0.0).r);
}

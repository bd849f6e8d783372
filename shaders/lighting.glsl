// Lighting and water shared by every pass. Needs frame_block.glsl included first.
//
// The water is a box of tinted, slightly murky water: light reaching a point is dimmed with its
// depth below the surface, and what the camera sees is mixed towards the water colour with the
// length of the ray's path through the water (Beer-Lambert), which makes depth readable.

// The camera ray to world point p: where it enters the tank (distance along the ray), whether
// it enters through the water surface, and its length up to p.
struct WaterRay {
    float path;       // metres of water between the entry point and p
    bool via_surface; // the ray comes in through the top (the water surface)
    float facing;     // |cos| of the angle between the ray and the entry face's normal
    float middle_y;   // the height (m) of the middle of the ray's path through the water
};

WaterRay water_ray(vec3 p) {
    vec3 dir;
    vec3 origin;
    if (camera.w > 0.5) {
        origin = camera.xyz;
        dir = normalize(p - origin);
    } else {
        dir = camera.xyz;
        origin = p - 10.0 * dir;
    }
    // Slab test. An axis-aligned ray has zero components; nudge them so 1/dir stays finite
    // (0 * inf would be NaN for a point on a slab plane).
    vec3 inv = 1.0 / mix(dir, vec3(1e-6), lessThan(abs(dir), vec3(1e-6)));
    vec3 t0 = (tank_lower.xyz - origin) * inv;
    vec3 t1 = (tank_upper.xyz - origin) * inv;
    vec3 tmin = min(t0, t1);
    float enter = max(max(tmin.x, tmin.y), max(tmin.z, 0.0));
    WaterRay ray;
    ray.path = max(dot(p - origin, dir) - enter, 0.0);
    ray.via_surface = tmin.y >= max(tmin.x, tmin.z) && tmin.y > 0.0;
    ray.facing = tmin.y >= max(tmin.x, tmin.z) ? abs(dir.y) : max(abs(dir.x), abs(dir.z));
    ray.middle_y = p.y - 0.5 * ray.path * dir.y;
    return ray;
}

// What the camera sees of p through the water: rgb is the light the water adds in front of p
// (scattered water colour and, seen through the surface, a Fresnel sheen of the bright room
// above), a the fraction of p's own light that gets through (Beer-Lambert along the path).
// The result is  rgb + a * colour(p).
vec4 water_view(vec3 p) {
    WaterRay ray = water_ray(p);
    float transmitted = exp(-water_colour.a * ray.path);
    // Shallow water glows with the light scattered down from the surface: the colour the
    // water adds shifts towards water_shallow near the top (water_shallow.a: how much; 0
    // leaves water_colour exactly).
    float shallow = clamp((ray.middle_y - tank_lower.y) / (tank_upper.y - tank_lower.y), 0.0, 1.0);
    vec3 scattered = water_colour.rgb
        + water_shallow.a * shallow * shallow * (water_shallow.rgb - water_colour.rgb);
    vec3 added = scattered * (1.0 - transmitted);
    if (ray.via_surface) {
        float fresnel = 0.02 + 0.98 * pow(1.0 - ray.facing, 5.0);
        added = added * (1.0 - fresnel) + vec3(0.55, 0.68, 0.72) * fresnel;
        transmitted *= 1.0 - fresnel;
    }
    return vec4(added, transmitted);
}

vec3 through_water(vec3 colour, vec3 p) {
    vec4 water = water_view(p);
    return water.rgb + water.a * colour;
}

vec3 towards_camera(vec3 p) {
    return camera.w > 0.5 ? normalize(camera.xyz - p) : -camera.xyz;
}

// Light arriving at p: dimmer deeper down (the surface is at tank_upper.y).
float depth_light(vec3 p) {
    float depth = clamp((tank_upper.y - p.y) / (tank_upper.y - tank_lower.y), 0.0, 1.0);
    return 1.0 - depth_darkening * depth;
}

// Hemisphere ambient for unit normal n: the lit surface above, the sand below.
vec3 ambient_light(vec3 n) {
    return mix(ambient_bottom.rgb, ambient_top.rgb, 0.5 + 0.5 * n.y);
}

// Diffuse + hemisphere ambient + a Blinn-Phong highlight for unit normal n and unit vector v
// towards the camera, before the light's dimming with depth, split into what multiplies the
// albedo and what adds to it: colour = albedo * multiply + add.
// ``caustic`` scales the direct light (diffuse and highlight; caustics.glsl), 1 for none.
void light_terms_caustic(vec3 n, vec3 v, float specular, float shininess, float caustic,
                         out vec3 multiply, out vec3 add) {
    vec3 l = light_direction.xyz;
    float diffuse = max(dot(n, l), 0.0);
    vec3 ambient = ambient_light(n);
    vec3 h = normalize(l + v);
    float highlight = pow(max(dot(n, h), 0.0), shininess) * step(0.0, dot(n, l));
    multiply = ambient + caustic * diffuse * light_colour.rgb;
    add = caustic * specular * highlight * light_colour.rgb;
}

void light_terms(vec3 n, vec3 v, float specular, float shininess, out vec3 multiply, out vec3 add) {
    light_terms_caustic(n, v, specular, shininess, 1.0, multiply, add);
}

// The share of the diffuse light at unit normal n that comes straight from the light (what
// caustics modulate), as a fraction of luminance: 0 facing away, below 1 for the ambient.
float direct_share(vec3 n) {
    const vec3 luminance = vec3(0.2126, 0.7152, 0.0722);
    float direct = max(dot(n, light_direction.xyz), 0.0) * dot(light_colour.rgb, luminance);
    return direct / (direct + dot(ambient_light(n), luminance));
}

vec3 shade_towards(vec3 n, vec3 v, vec3 albedo, float specular, float shininess) {
    vec3 multiply;
    vec3 add;
    light_terms(n, v, specular, shininess, multiply, add);
    return albedo * multiply + add;
}

// A little light wraps round the silhouette (scattering in the water and the skin), which
// separates a fish from a dark background without outlining it.
vec3 rim_light(vec3 n, vec3 v) {
    float edge = 1.0 - abs(dot(n, v));
    return 0.10 * edge * edge * edge * ambient_top.rgb;
}

// The same at world point p, dimmed with depth.
vec3 shade(vec3 p, vec3 n, vec3 albedo, float specular, float shininess) {
    return shade_towards(n, towards_camera(p), albedo, specular, shininess) * depth_light(p);
}

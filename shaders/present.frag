#version 330 core
// Each pixel takes the texel at the same place: a copy with no filtering and no format work.
uniform sampler2D u_image;

out vec4 out_colour;

void main() {
    out_colour = texelFetch(u_image, ivec2(gl_FragCoord.xy), 0);
}

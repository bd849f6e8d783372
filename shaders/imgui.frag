#version 330 core
// Dear ImGui's fragments: the vertex colour times the texture (the font atlas, whose white
// pixel serves untextured shapes). With UNTEXTURED defined, the colour alone: the renderer
// draws large untextured areas (window and plot backgrounds) with that variant, since the
// texture fetch is a large part of the cost of a pixel on a software rasteriser.

#ifndef UNTEXTURED
uniform sampler2D u_texture;

in vec2 v_uv;
#endif
in vec4 v_colour;

layout(location = 0) out vec4 out_colour;

void main() {
#ifdef UNTEXTURED
    out_colour = v_colour;
#else
    out_colour = v_colour * texture(u_texture, v_uv);
#endif
}

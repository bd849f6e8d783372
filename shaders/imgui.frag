#version 330 core
// Dear ImGui's fragments: the vertex colour times the texture (the font atlas, whose white
// pixel serves untextured shapes).

uniform sampler2D u_texture;

in vec2 v_uv;
in vec4 v_colour;

layout(location = 0) out vec4 out_colour;

void main() {
    out_colour = v_colour * texture(u_texture, v_uv);
}

#version 330 core
// Dear ImGui's vertices: positions in display pixels (origin top-left, y down), mapped to
// clip space over the display rectangle the draw data covers. UNTEXTURED: no uv (see
// imgui.frag).

in vec2 in_position;  // display pixels
in vec4 in_colour;    // unsigned bytes, normalised to 0..1
#ifndef UNTEXTURED
in vec2 in_uv;
out vec2 v_uv;
#endif

uniform vec2 u_display_pos;   // display pixels of the top-left corner
uniform vec2 u_display_size;  // display pixels

out vec4 v_colour;

void main() {
    vec2 unit = (in_position - u_display_pos) / u_display_size;  // 0..1, y down
    gl_Position = vec4(2.0 * unit.x - 1.0, 1.0 - 2.0 * unit.y, 0.0, 1.0);
#ifndef UNTEXTURED
    v_uv = in_uv;
#endif
    v_colour = in_colour;
}

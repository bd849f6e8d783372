#version 330 core
// Dear ImGui's vertices: positions in display pixels (origin top-left, y down), mapped to
// clip space over the display rectangle the draw data covers.

in vec2 in_position;  // display pixels
in vec2 in_uv;
in vec4 in_colour;    // unsigned bytes, normalised to 0..1

uniform vec2 u_display_pos;   // display pixels of the top-left corner
uniform vec2 u_display_size;  // display pixels

out vec2 v_uv;
out vec4 v_colour;

void main() {
    vec2 unit = (in_position - u_display_pos) / u_display_size;  // 0..1, y down
    gl_Position = vec4(2.0 * unit.x - 1.0, 1.0 - 2.0 * unit.y, 0.0, 1.0);
    v_uv = in_uv;
    v_colour = in_colour;
}

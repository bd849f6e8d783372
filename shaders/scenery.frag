#version 330 core
// Scenery, plants and the room: the colour was computed per vertex.
in vec3 v_colour;

layout(location = 0) out vec4 out_colour;
layout(location = 1) out int out_id;

void main() {
    out_colour = vec4(v_colour, 1.0);
    out_id = 0;
}

"""The aquarium window: input events, the ImGui renderer and input, recording."""

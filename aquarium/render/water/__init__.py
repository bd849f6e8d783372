"""Light and water: caustics, light shafts, the surface seen from below, bubbles and motes,
and the fish's contact shadows on the floor (each drawn only under its SceneFeatures flag)."""

"""The fish model's levels of detail, in a module of their own so that the command line can
offer them without loading the model (scipy, OpenCV)."""

# (along, around, fin detail) per level, finest first: ≈ 1950, 600, 200 and 116 triangles.
LEVELS = ((30, 32, 0), (18, 16, 1), (9, 10, 2), (8, 6, 3))
# The level silhouettes are filled from: smooth enough for matching at video resolution.
SILHOUETTE_LEVEL = 1

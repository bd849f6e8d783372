"""The procedural carp (beat-and-glide): a generator of test motion with known ground truth for
the extractor and the segmentation, not the paper's method (that is :mod:`aquarium.motion`)."""

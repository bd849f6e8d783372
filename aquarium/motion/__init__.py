"""Motion: segmentation of captured tracks, the segment library, the segment graph, scheduling."""

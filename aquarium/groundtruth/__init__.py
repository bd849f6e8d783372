"""Ground truth for the extractor (issue 8): two-view lab recordings of known poses, and the
comparison of extracted poses with the truth.

numpy and OpenCV only, never GL. The fish drawn here is deliberately not the extractor's
model (:mod:`aquarium.groundtruth.fish`), so a measurement includes model mismatch as real
video has it.
"""

"""Aquarium: a virtual aquarium whose fish move the way filmed fish moved.

Subpackages: ``body`` (the fish model, pure numpy), ``motion`` (segmentation, segment graph,
scheduler, steering), ``render`` (moderngl). ``pose`` holds the 9-parameter pose conventions.
"""

__version__ = "0.1.0"

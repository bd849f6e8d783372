"""The extractor (paper 3.3): two synchronised videos of a fish -> 9-parameter poses.

numpy, scipy and OpenCV only; never imports the renderer or the app.
"""

from aquarium.extract.calibration import Calibration, read_calibration, write_calibration

__all__ = ["Calibration", "read_calibration", "write_calibration"]

"""The extractor (paper 3.3): two synchronised videos of a fish -> 9-parameter poses.

numpy, scipy and OpenCV only; never imports the renderer or the app.

Public surface::

    from aquarium.extract import Calibration, read_calibration, write_calibration
    from aquarium.extract import Extraction, extract_poses
"""

from aquarium.extract.calibration import Calibration, read_calibration, write_calibration
from aquarium.extract.tracker import Extraction, extract_poses

__all__ = ["Calibration", "Extraction", "extract_poses", "read_calibration", "write_calibration"]

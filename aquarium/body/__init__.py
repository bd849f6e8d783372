"""The fish body model: skeleton kinematics, shape profiles, NURBS surface, fins, meshes and
silhouettes — pure numpy, scipy and OpenCV, no GL (DESIGN.md).

Public surface::

    from aquarium.body import FishShape, FishModel, joint_positions
"""

from aquarium.lazy_exports import lazy_exports

_HOMES = {
    "LEVELS": "aquarium.body.levels",
    "SILHOUETTE_LEVEL": "aquarium.body.levels",
    "FishMesh": "aquarium.body.mesh",
    "FishModel": "aquarium.body.model",
    "FishShape": "aquarium.body.shape",
    "joint_positions": "aquarium.body.skeleton",
}
__all__ = sorted(_HOMES)
__getattr__, __dir__ = lazy_exports(__name__, _HOMES)

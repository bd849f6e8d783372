"""The fish body model: skeleton kinematics, shape profiles, NURBS surface, fins, meshes and
silhouettes — pure numpy, scipy and OpenCV, no GL (DESIGN.md).

Public surface::

    from aquarium.body import FishShape, FishModel, joint_positions
"""

from aquarium.body.mesh import FishMesh
from aquarium.body.model import LEVELS, SILHOUETTE_LEVEL, FishModel
from aquarium.body.shape import FishShape
from aquarium.body.skeleton import joint_positions

__all__ = ["LEVELS", "SILHOUETTE_LEVEL", "FishMesh", "FishModel", "FishShape", "joint_positions"]

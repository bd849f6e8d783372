"""``aquarium model --pose "a0=10,a1=10" --out fish.obj``: export the fish body as an OBJ."""

from __future__ import annotations

import numpy as np

from aquarium.body.levels import LEVELS
from aquarium.errors import AquariumError
from aquarium.fileio import check_writable
from aquarium.pose import PARAMS

# Keys in metres; every other pose key is an angle in degrees.
METRE_KEYS = ("gx", "gy", "gz")


def parse_pose(text: str) -> np.ndarray:
    """``"a0=10,ry=-20,gx=0.1"`` -> pose (9,) radians; keys left out are 0.

    ``gx gy gz`` in metres, ``ry rz a0..a3`` in degrees. Raises :class:`AquariumError` naming
    the bad item."""
    values = dict.fromkeys(PARAMS, 0.0)
    seen = set()
    for item in (part.strip() for part in text.split(",")):
        if not item:
            continue
        key, sep, number = (piece.strip() for piece in item.partition("="))
        if not sep:
            raise AquariumError(f"--pose: expected KEY=VALUE, got {item!r}")
        if key not in values:
            raise AquariumError(f"--pose: unknown key {key!r} (keys: {' '.join(PARAMS)})")
        if key in seen:
            raise AquariumError(f"--pose: key {key!r} given twice")
        seen.add(key)
        try:
            value = float(number)
        except ValueError:
            raise AquariumError(f"--pose: {key} is not a number: {number!r}") from None
        if not np.isfinite(value):
            raise AquariumError(f"--pose: {key} must be finite, got {number!r}")
        values[key] = value if key in METRE_KEYS else float(np.radians(value))
    return np.array([values[key] for key in PARAMS])


def register(subparsers) -> None:
    parser = subparsers.add_parser(
        "model",
        help="export the fish body in a pose as a Wavefront OBJ mesh",
        description=(
            "Write the fish model (NURBS body and fins) in one pose as an OBJ file with "
            "positions, uv and normals. Pose keys: gx gy gz in metres, ry rz a0 a1 a2 a3 in "
            "degrees; keys left out are 0 (G at the origin, a straight fish facing +x)."
        ),
    )
    parser.add_argument("--pose", default="", metavar="KEY=VALUE,...", help='e.g. "a0=10,a1=10"')
    parser.add_argument("--out", required=True, metavar="FISH.obj", help="the OBJ file to write")
    parser.add_argument(
        "--length", default="0.2", metavar="METRES", help="body length, snout to the tail base"
    )
    parser.add_argument(
        "--level",
        default="0",
        metavar="N",
        help=f"level of detail, 0 (finest) .. {len(LEVELS) - 1} (coarsest); default 0",
    )
    parser.set_defaults(func=run)


def _length(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise AquariumError(f"--length: not a number: {text!r}") from None
    if not (np.isfinite(value) and value > 0):
        raise AquariumError(f"--length: must be a positive number of metres, got {text!r}")
    return value


def _level(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise AquariumError(f"--level: not a whole number: {text!r}") from None
    if not 0 <= value < len(LEVELS):
        raise AquariumError(f"--level: must be 0..{len(LEVELS) - 1}, got {value}")
    return value


def run(args) -> int:
    from aquarium.body import FishModel, FishShape
    from aquarium.body.obj import write_obj

    pose = parse_pose(args.pose)
    length = _length(args.length)
    level = _level(args.level)
    check_writable(args.out)
    model = FishModel(FishShape(length=length))
    mesh = model.mesh(level)
    positions, normals = mesh.evaluate(model.control_nets(pose[None])[0])
    write_obj(
        args.out,
        positions,
        normals,
        mesh.uv,
        mesh.triangles,
        comment=f"aquarium fish model, length {length} m, level {level}, pose {args.pose!r}",
    )
    print(f"wrote {args.out}: {mesh.n_vertices} vertices, {mesh.n_triangles} triangles")
    return 0

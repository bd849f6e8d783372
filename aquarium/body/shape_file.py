"""A calibrated body on disk: ``poses.shape.json`` beside an extractor's ``poses.csv``, and the
``shape`` object a segment library carries (so the renderer can draw the filmed species).

```json
{"format": "aquarium-shape", "version": 1, "length": 0.0041, "max_width": 0.00052,
 "max_height": 0.0006, "widest_at": 0.18, "tallest_at": 0.38, "peduncle_width": 0.2,
 "peduncle_height": 0.36}
```

Lengths in metres, stations and peduncle sizes as fractions (see :class:`FishShape`);
``snout_width`` and ``snout_height`` may be absent (files written before they existed): the
round snout, 0.5.
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import asdict

from aquarium.body.shape import FishShape
from aquarium.errors import AquariumError
from aquarium.fileio import atomic_text, read_json

FORMAT = "aquarium-shape"
VERSION = 1
FIELDS = tuple(asdict(FishShape()).keys())
OPTIONAL = {"snout_width": 0.5, "snout_height": 0.5}


def shape_document(shape: FishShape) -> dict:
    """The JSON object (plain dict) of ``shape``."""
    return {"format": FORMAT, "version": VERSION,
            **{name: float(value) for name, value in asdict(shape).items()}}


def shape_from_document(doc, where: str) -> FishShape:
    """The :class:`FishShape` of a parsed document; any defect raises one-line
    :class:`AquariumError` beginning with ``where`` (the file, and the key if nested)."""
    if not isinstance(doc, dict):
        raise AquariumError(f"{where}: expected an object")
    if doc.get("format") != FORMAT or doc.get("version") != VERSION:
        raise AquariumError(
            f"{where}: expected format {FORMAT!r} version {VERSION}, got "
            f"{doc.get('format')!r} version {doc.get('version')!r}"
        )
    values = {}
    for name in FIELDS:
        value = doc.get(name, OPTIONAL.get(name))
        if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(
            value
        ):
            raise AquariumError(f"{where}: {name} must be a number, got {json.dumps(value)}")
        values[name] = float(value)
    try:
        return FishShape(**values)
    except ValueError as err:
        raise AquariumError(f"{where}: {err}") from None


def write_shape(path: os.PathLike | str, shape: FishShape) -> None:
    """Write ``shape`` to ``path`` as JSON, atomically."""
    with atomic_text(path) as f:
        f.write(json.dumps(shape_document(shape)) + "\n")


def read_shape(path: os.PathLike | str) -> FishShape:
    """Read a shape file; any defect raises one-line :class:`AquariumError` naming it."""
    return shape_from_document(read_json(path), str(path))


def shape_path_for(poses_path: os.PathLike | str) -> str:
    """Where the shape of ``poses_path`` lives: ``poses.csv`` -> ``poses.shape.json``."""
    root, _ = os.path.splitext(os.fspath(poses_path))
    return root + ".shape.json"

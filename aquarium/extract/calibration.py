"""The two cameras' pixel mappings and the tank they film: ``calib.json`` (issue 8).

```json
{"format": "aquarium-calibration", "version": 1,
 "tank": [0.9, 0.45, 0.45],
 "top":  {"size": [640, 480], "centre": [0.0, 0.0],   "pixels_per_metre": 700.0},
 "side": {"size": [640, 480], "centre": [0.0, 0.225], "pixels_per_metre": 700.0}}
```

``tank`` is width × height × depth (x, y, z) in metres, origin at the centre of the floor
(DESIGN.md). Each view is an orthographic :class:`~aquarium.views.OrthoView`: the top view's
columns grow with x and rows with z; the side view maps like OrthoView ``"front"`` (columns
with x, rows with -y). ``centre`` is the world point (x, z) or (x, y) at the image centre. A
view may add ``"mirror": true`` when its columns grow with -x. ``side`` may be absent (a top
view alone).
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass

from aquarium.errors import AquariumError
from aquarium.fileio import atomic_text, read_json
from aquarium.tank import Tank
from aquarium.views import OrthoView

FORMAT = "aquarium-calibration"
VERSION = 1
# The OrthoView name each calib.json view maps like.
VIEW_NAMES = {"top": "top", "side": "front"}
VIEW_KEYS = ("size", "centre", "pixels_per_metre", "mirror")
# Two sides of a calibration rectangle may give scales this far apart (fraction) at most.
SCALE_TOLERANCE = 0.05


@dataclass(frozen=True)
class Calibration:
    """The tank (its inner size, metres) and the views that film it.

    ``top`` is an OrthoView named "top"; ``side`` one named "front", or None without a side
    view.
    """

    tank: Tank
    top: OrthoView
    side: OrthoView | None = None

    def view(self, which: str) -> OrthoView | None:
        """The view ``"top"`` or ``"side"``."""
        return self.top if which == "top" else self.side


def read_calibration(path: os.PathLike | str) -> Calibration:
    """Read and check ``calib.json``; any defect raises one-line :class:`AquariumError`."""
    doc = read_json(path)

    def fail(problem: str) -> AquariumError:
        return AquariumError(f"{path}: {problem}")

    if not isinstance(doc, dict):
        raise fail("expected a JSON object")
    if doc.get("format") != FORMAT:
        raise fail(f"format must be {FORMAT!r}, got {doc.get('format')!r}")
    if doc.get("version") != VERSION:
        raise fail(f"version {doc.get('version')!r} is not supported (expected {VERSION})")
    unknown = sorted(set(doc) - {"format", "version", "tank", "top", "side"})
    if unknown:
        raise fail(f"unknown key(s) {', '.join(unknown)}")
    tank = _numbers(doc.get("tank"), 3, "tank", fail, positive=True)
    if "top" not in doc:
        raise fail("missing key 'top'")
    views = {
        which: _view(doc[which], which, fail) for which in ("top", "side") if which in doc
    }
    return Calibration(tank=Tank(*tank), top=views["top"], side=views.get("side"))


def _numbers(value, count: int, where: str, fail, positive: bool = False) -> list[float]:
    if (
        not isinstance(value, list)
        or len(value) != count
        or any(isinstance(v, bool) or not isinstance(v, int | float) for v in value)
    ):
        raise fail(f"{where}: expected a list of {count} numbers, got {json.dumps(value)[:40]}")
    if not all(math.isfinite(v) and (v > 0 or not positive) for v in value):
        kind = "positive finite" if positive else "finite"
        raise fail(f"{where}: every value must be {kind}, got {json.dumps(value)}")
    return [float(v) for v in value]


def _view(value, which: str, fail) -> OrthoView:
    if not isinstance(value, dict):
        raise fail(f"{which}: expected an object")
    unknown = sorted(set(value) - set(VIEW_KEYS))
    if unknown:
        raise fail(f"{which}: unknown key(s) {', '.join(unknown)}")
    for key in VIEW_KEYS[:3]:
        if key not in value:
            raise fail(f"{which}: missing key {key!r}")
    size = _numbers(value["size"], 2, f"{which}.size", fail, positive=True)
    if not all(v == int(v) for v in size):
        raise fail(f"{which}.size: expected whole pixel counts, got {json.dumps(value['size'])}")
    centre = _numbers(value["centre"], 2, f"{which}.centre", fail)
    (ppm,) = _numbers([value["pixels_per_metre"]], 1, f"{which}.pixels_per_metre", fail, True)
    mirror = value.get("mirror", False)
    if not isinstance(mirror, bool):
        raise fail(f"{which}.mirror: expected true or false, got {json.dumps(mirror)[:40]}")
    return OrthoView(
        name=VIEW_NAMES[which],
        size=(int(size[0]), int(size[1])),
        centre=(centre[0], centre[1]),
        pixels_per_metre=ppm,
        mirror=mirror,
    )


def calibration_document(calibration: Calibration) -> dict:
    """The calib.json document of ``calibration`` (what :func:`write_calibration` writes)."""
    doc = {"format": FORMAT, "version": VERSION, "tank": [float(v) for v in calibration.tank.size]}
    for which in ("top", "side"):
        view = calibration.view(which)
        if view is None:
            continue
        entry = {
            "size": [int(view.size[0]), int(view.size[1])],
            "centre": [float(view.centre[0]), float(view.centre[1])],
            "pixels_per_metre": float(view.pixels_per_metre),
        }
        if view.mirror:
            entry["mirror"] = True
        doc[which] = entry
    return doc


def write_calibration(path: os.PathLike | str, calibration: Calibration) -> None:
    """Write ``calibration`` to ``path`` as calib.json, atomically (one line per view)."""
    doc = calibration_document(calibration)
    head = {k: doc[k] for k in ("format", "version")}
    lines = [json.dumps(head)[1:-1], f'"tank": {json.dumps(doc["tank"])}']
    lines += [f'"{which}": {json.dumps(doc[which])}' for which in ("top", "side") if which in doc]
    with atomic_text(path) as f:
        f.write("{" + ",\n ".join(lines) + "}\n")


def view_from_rectangle(
    which: str,
    image_size: tuple[int, int],
    rectangle: tuple[float, float, float, float],
    tank: Tank,
    mirror: bool = False,
) -> OrthoView:
    """The view in which the tank's inner rectangle appears at ``rectangle`` pixels.

    ``rectangle`` is (x0, y0, x1, y1) in image pixels (OrthoView coordinates: a pixel's
    centre at +0.5): the top view shows the tank's x × z extent, the side view its x × y
    extent (water surface at y0, floor at y1). Its scale is the mean of the two sides' scales;
    sides whose scales differ by more than :data:`SCALE_TOLERANCE` raise
    :class:`AquariumError` naming the view and by how much.
    """
    x0, y0, x1, y1 = (float(v) for v in rectangle)
    if not (x1 > x0 and y1 > y0):
        raise AquariumError(f"--{which}-rect: expected X0 < X1 and Y0 < Y1, got {rectangle}")
    across = tank.depth if which == "top" else tank.height
    scale_x, scale_y = (x1 - x0) / tank.width, (y1 - y0) / across
    ppm = (scale_x + scale_y) / 2
    apart = abs(scale_x - scale_y) / ppm
    if apart > SCALE_TOLERANCE:
        raise AquariumError(
            f"--{which}-rect: its width gives {scale_x:.1f} px/m and its height "
            f"{scale_y:.1f} px/m, {apart:.1%} apart (at most {SCALE_TOLERANCE:.0%}): "
            "check the rectangle against the tank size"
        )
    w, h = image_size
    col, row = (x0 + x1) / 2, (y0 + y1) / 2  # the image of the tank's centre line
    centre_x = (col - w / 2) / ppm if mirror else (w / 2 - col) / ppm
    if which == "top":
        centre = (centre_x, (h / 2 - row) / ppm)
    else:
        centre = (centre_x, tank.height / 2 - (h / 2 - row) / ppm)
    return OrthoView(VIEW_NAMES[which], (int(w), int(h)), centre, ppm, mirror)

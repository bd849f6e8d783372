"""Argument types shared by several subcommands; each rejects bad text with one line."""

from __future__ import annotations

import argparse
from collections.abc import Callable

from aquarium.errors import AquariumError


def parse_option(option: str, text: str, parse: Callable[[str], object]):
    """Apply one of the types below to an option's text, turning its complaint into the one
    line an :class:`AquariumError` prints (for options checked after parsing, before work)."""
    try:
        return parse(text)
    except argparse.ArgumentTypeError as err:
        raise AquariumError(f"{option}: {err}") from None


def in_range(option: str, value: float, low: float, high: float) -> float:
    """``value`` if it lies in [low, high], else one line naming ``option``."""
    if not low <= value <= high:
        raise AquariumError(
            f"{option}: must be between {_number(low)} and {_number(high)}, got {_number(value)}"
        )
    return value


def _number(value: float) -> str:
    return f"{value:g}" if isinstance(value, float) else str(value)


def size(text: str) -> tuple[int, int]:
    """``"1280x720"`` -> ``(1280, 720)``."""
    try:
        w, h = (int(part) for part in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected WIDTHxHEIGHT, got {text!r}") from None
    if not (1 <= w <= 8192 and 1 <= h <= 8192):
        raise argparse.ArgumentTypeError(f"size {text!r} must be between 1x1 and 8192x8192")
    return w, h


def tank(text: str) -> tuple[float, float, float]:
    """``"0.9x0.45x0.45"`` -> ``(0.9, 0.45, 0.45)`` metres (x, y, z)."""
    try:
        dims = tuple(float(part) for part in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected WxHxD in metres, got {text!r}") from None
    if len(dims) != 3 or not all(d > 0 for d in dims):
        raise argparse.ArgumentTypeError(f"expected three positive sizes WxHxD, got {text!r}")
    return dims


def add_scene(parser: argparse.ArgumentParser) -> None:
    """``--scene full|minimal`` (default full): the aquarium's scenery, room and water effects,
    or the bare tank."""
    from aquarium.render.features import SCENE_NAMES

    parser.add_argument("--scene", default="full", metavar="|".join(SCENE_NAMES),
                        help="full (scenery, plants, the room, light and water effects) or "
                        "minimal (the bare tank, fastest); default full")


def scene(text: str):
    """``"full"`` or ``"minimal"`` -> the :class:`~aquarium.render.features.SceneFeatures`."""
    from aquarium.render.features import SCENE_NAMES, scene_features

    if text not in SCENE_NAMES:
        raise argparse.ArgumentTypeError(f"expected one of {', '.join(SCENE_NAMES)}, got {text!r}")
    return scene_features(text)


def positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a number of at least 1, got {value}")
    return value


def non_negative_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if value < 0:
        raise argparse.ArgumentTypeError(f"expected a number of at least 0, got {value}")
    return value


def positive_float(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not value > 0:
        raise argparse.ArgumentTypeError(f"expected a positive number, got {text!r}")
    return value


def add_video_pair(parser: argparse.ArgumentParser, side_help: str) -> None:
    """The ``--top`` (required) and ``--side`` videos that the extractor's commands (calibrate,
    extract) take, in that order."""
    parser.add_argument("--top", metavar="TOP.mp4", required=True, help="the top view")
    parser.add_argument("--side", metavar="SIDE.mp4", help=side_help)

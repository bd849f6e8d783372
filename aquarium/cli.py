"""The ``aquarium`` command line: one subcommand per module in :mod:`aquarium.commands`.

Each command module offers ``register(subparsers)``, which adds its parser and sets
``func`` (taking the parsed arguments, returning an exit code). A user mistake raises
:class:`AquariumError`; it is printed as one line and the exit code is 2.
"""

from __future__ import annotations

import argparse
import importlib
import sys

from aquarium import __version__
from aquarium.errors import AquariumError

# Modules under aquarium.commands, in the order `aquarium --help` lists them.
# Options of `aquarium` itself; any other leading option belongs to the default command, app.
TOP_LEVEL_OPTIONS = ("-h", "--help", "--version")
COMMANDS = ("app", "render", "model", "swim", "segment", "synth", "groundtruth", "calibrate",
            "extract")


class OneLineParser(argparse.ArgumentParser):
    """An argument parser whose complaints are one line (the usage is one ``--help`` away)."""

    def error(self, message: str):
        self.exit(2, f"{self.prog}: error: {message} (see {self.prog} --help)\n")


def build_parser() -> argparse.ArgumentParser:
    parser = OneLineParser(
        prog="aquarium",
        description="A virtual aquarium whose fish move the way filmed fish moved.",
    )
    parser.add_argument("--version", action="version", version=f"aquarium {__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND")
    for name in COMMANDS:
        try:
            module = importlib.import_module(f"aquarium.commands.{name}")
        except ModuleNotFoundError as err:
            if err.name != f"aquarium.commands.{name}":
                raise
            continue  # a command not built yet is simply not offered
        module.register(subparsers)
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = build_parser()
    argv = sys.argv[1:] if argv is None else list(argv)
    if not argv or (argv[0].startswith("-") and argv[0] not in TOP_LEVEL_OPTIONS):
        # Plain `aquarium` (with app's options or none) opens the window.
        argv = ["app", *argv]
    args = parser.parse_args(argv)
    try:
        return int(args.func(args) or 0)
    except AquariumError as err:
        print(f"aquarium {args.command}: error: {err}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print(f"aquarium {args.command}: interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":
    sys.exit(main())

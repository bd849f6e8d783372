"""Subcommands of the ``aquarium`` CLI, one module each (see :mod:`aquarium.cli`)."""

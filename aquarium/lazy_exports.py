"""Public names of a package imported when first asked for (PEP 562), so that importing one
of its modules loads only what that module needs: the command line reads a few constants from
``aquarium.render`` and ``aquarium.body`` without loading moderngl, OpenCV or scipy.sparse."""

from __future__ import annotations

import sys
from collections.abc import Callable
from importlib import import_module


def lazy_exports(package: str, homes: dict[str, str]) -> tuple[Callable, Callable]:
    """The module ``__getattr__`` and ``__dir__`` for ``package`` whose public names are
    ``homes`` (name -> the module that defines it). A name is imported on first use and then
    kept in the package's namespace."""

    def __getattr__(name: str):
        home = homes.get(name)
        if home is None:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(import_module(home), name)
        setattr(sys.modules[package], name, value)
        return value

    def __dir__() -> list[str]:
        return sorted({*vars(sys.modules[package]), *homes})

    return __getattr__, __dir__

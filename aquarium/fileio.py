"""Writing files so that a failure never leaves half an output behind."""

from __future__ import annotations

import contextlib
import json
import os
import tempfile
from collections.abc import Iterator
from pathlib import Path

from aquarium.errors import AquariumError


def check_writable(path: str | os.PathLike) -> Path:
    """Fail with one line unless ``path`` can be created: its folder exists and is writable."""
    path = Path(path)
    folder = path.parent if str(path.parent) else Path(".")
    if path.is_dir():
        raise AquariumError(f"{path}: is a folder, not a file")
    if not folder.is_dir():
        raise AquariumError(f"{path}: folder {folder} does not exist")
    if not os.access(folder, os.W_OK):
        raise AquariumError(f"{path}: folder {folder} is not writable")
    return path


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike, *, overwrite: bool = True) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; move it onto ``path`` only on success.

    The temporary name keeps the suffix of ``path`` so that writers choosing a format by
    extension (OpenCV, imageio) still see it. With ``overwrite=False`` an existing ``path`` is
    never replaced, even one that appears while the block runs: the finished file is linked
    to ``path`` only if that name is still free, else :class:`FileExistsError`.
    """
    path = check_writable(path)
    if not overwrite and path.exists():
        raise FileExistsError(f"{path}: already exists")
    fd, tmp = tempfile.mkstemp(prefix=f".{path.stem}-", suffix=path.suffix, dir=path.parent)
    os.close(fd)
    tmp_path = Path(tmp)
    # mkstemp creates the file private (0600); the output should get the usual permissions.
    os.chmod(tmp_path, 0o666 & ~_umask())
    try:
        yield tmp_path
        if overwrite:
            os.replace(tmp_path, path)
        else:
            os.link(tmp_path, path)  # fails if the name was taken meanwhile
    finally:
        tmp_path.unlink(missing_ok=True)


@contextlib.contextmanager
def atomic_text(path: str | os.PathLike, newline: str | None = "") -> Iterator:
    """Open a text file for writing that appears at ``path`` only when the block succeeds."""
    with atomic_path(path) as tmp, open(tmp, "w", encoding="utf-8", newline=newline) as f:
        yield f


def read_json(path: str | os.PathLike):
    """The parsed JSON document at ``path``; a missing, unreadable or malformed file raises
    one-line :class:`AquariumError` naming it."""
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except FileNotFoundError:
        raise AquariumError(f"{path}: no such file") from None
    except IsADirectoryError:
        raise AquariumError(f"{path}: is a folder, not a file") from None
    except (OSError, UnicodeDecodeError) as err:
        raise AquariumError(f"{path}: cannot read ({err.__class__.__name__}: {err})") from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as err:
        raise AquariumError(
            f"{path}: not JSON ({err.msg} at line {err.lineno} column {err.colno})"
        ) from None

"""GLSL sources loaded by name from ``shaders/`` (shipped as ``aquarium.shaders``), with
``#include`` and ``#define``.

Shader files ship inside the package (they are package data), so they are found through
:mod:`importlib.resources`, never through the working directory. Every file must start with a
``#version`` line. ``#include "name.glsl"`` pastes another shader file (or a generated source
registered with :func:`register_generated`); a ``#line`` directive follows every splice so
that compiler messages can be mapped back to the file they came from, and every compile or link
error names the files involved.
"""

from __future__ import annotations

import re
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from functools import lru_cache
from importlib import resources

import moderngl

_INCLUDE = re.compile(r'^\s*#include\s+"([^"]+)"\s*$')
# Mesa writes "0:12(5): error: ..."; other drivers "ERROR: 0:12: ...". The first number is the
# source-string number we put into each #line directive.
_LOCATION = re.compile(r"\b(\d+):(\d+)\b")

_generated: dict[str, str] = {}


class ShaderError(RuntimeError):
    """A shader that is missing, malformed, fails to compile or link, or lacks an attribute.

    This is a programming error in the package, not a user mistake, so it is not an
    :class:`~aquarium.errors.AquariumError`.
    """


def register_generated(name: str, source: str) -> None:
    """Make ``source`` available under ``name``, as if it were a file in ``shaders/``.

    Used for declarations derived from Python (the std140 uniform blocks, included without a
    ``#version`` line) so that the Python and GLSL sides cannot drift apart.
    """
    _generated[name] = source
    _assemble.cache_clear()


@lru_cache(maxsize=128)
def read_shader_file(name: str) -> str:
    """The text of ``shaders/<name>``; :class:`ShaderError` if it does not exist."""
    path = resources.files("aquarium.shaders").joinpath(name)
    try:
        return path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise ShaderError(f"shader file {name!r} not found in aquarium.shaders") from None


@dataclass(frozen=True)
class ShaderSource:
    """One assembled stage: ``text`` ready to compile, and ``files``, the name of every file
    spliced into it, indexed by the source-string number used in its ``#line`` directives."""

    name: str
    text: str
    files: tuple[str, ...]

    def explain(self, message: str) -> str:
        """Rewrite ``N:LINE`` locations in a compiler message as ``file:LINE``."""

        def replace(match: re.Match) -> str:
            index, line = int(match.group(1)), match.group(2)
            if index < len(self.files):
                return f"{self.files[index]}:{line}"
            return match.group(0)

        return _LOCATION.sub(replace, message)


def _body(name: str) -> str:
    if name in _generated:
        return _generated[name]
    return read_shader_file(name)


@lru_cache(maxsize=128)
def _assemble(name: str, defines: tuple[tuple[str, str], ...]) -> ShaderSource:
    text = _body(name)
    first, _, rest = text.partition("\n")
    if not first.startswith("#version"):
        raise ShaderError(f"{name}: the first line must be a #version directive, got {first!r}")
    files: list[str] = [name]
    out: list[str] = [first]
    out += [f"#define {key} {value}".rstrip() for key, value in defines]
    out.append("#line 2 0")

    def splice(source: str, index: int, stack: tuple[str, ...], first_line: int) -> None:
        for number, line in enumerate(source.split("\n"), start=first_line):
            match = _INCLUDE.match(line)
            if not match:
                out.append(line)
                continue
            child = match.group(1)
            if child in stack:
                chain = " -> ".join((*stack, child))
                raise ShaderError(f"{stack[-1]}:{number}: #include cycle {chain}")
            try:
                child_text = _body(child)
            except ShaderError:
                raise ShaderError(f"{stack[-1]}:{number}: cannot include {child!r}") from None
            if child_text.startswith("#version"):
                raise ShaderError(f"{child}: an included file must not have a #version line")
            files.append(child)
            child_index = len(files) - 1
            out.append(f"#line 1 {child_index}")
            splice(child_text, child_index, (*stack, child), 1)
            out.append(f"#line {number + 1} {index}")

    splice(rest, 0, (name,), 2)  # the #version line was line 1
    return ShaderSource(name=name, text="\n".join(out) + "\n", files=tuple(files))


def shader_source(name: str, defines: Mapping[str, object] | None = None) -> ShaderSource:
    """Assemble shader file ``name`` with ``#define KEY VALUE`` for each of ``defines``."""
    items = tuple(sorted((str(k), str(v)) for k, v in (defines or {}).items()))
    return _assemble(name, items)


def create_program(
    ctx: moderngl.Context,
    vertex: str,
    fragment: str,
    *,
    defines: Mapping[str, object] | None = None,
    attributes: Iterable[str] = (),
) -> moderngl.Program:
    """Compile and link ``vertex`` + ``fragment`` (file names) into a program.

    ``attributes`` are the vertex inputs the caller will bind; each must survive linking, or a
    :class:`ShaderError` names the missing ones (a silently dropped attribute would otherwise
    draw garbage).
    """
    stages = [shader_source(vertex, defines), shader_source(fragment, defines)]
    try:
        program = ctx.program(vertex_shader=stages[0].text, fragment_shader=stages[1].text)
    except moderngl.Error as err:
        raise ShaderError(_describe_failure(str(err), stages)) from None
    missing = [name for name in attributes if name not in program]
    if missing:
        raise ShaderError(
            f"{vertex} + {fragment}: attribute(s) {', '.join(missing)} missing after linking"
        )
    return program


def _describe_failure(message: str, stages: list[ShaderSource]) -> str:
    """One line naming the files, with each stage's ``N:LINE`` mapped to ``file:LINE``."""
    # moderngl heads each stage's log with a line "vertex_shader" / "fragment_shader".
    headers = {"vertex_shader": stages[0], "fragment_shader": stages[1]}
    current: ShaderSource | None = None
    parts: list[str] = []
    for raw in message.splitlines():
        line = raw.strip()
        if not line or set(line) == {"="}:
            continue
        if line in headers:
            current = headers[line]
            parts.append(f"[{current.name}]")
        elif current is not None:
            parts.append(current.explain(line))
        else:
            parts.append(line)
    return " + ".join(stage.name for stage in stages) + ": " + " ".join(parts)

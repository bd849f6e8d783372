"""Shader loading: files by name, #version, #include, #define, errors that name the file, and
the std140 frame block matching what GL reports."""

from __future__ import annotations

import numpy as np
import pytest

from aquarium.render import attributes as attr
from aquarium.render.shaders import (
    ShaderError,
    create_program,
    read_shader_file,
    register_generated,
    shader_source,
)
from aquarium.render.uniforms import FRAME


def test_every_shader_file_starts_with_version():
    for name in ("tank.vert", "tank.frag", "fish_body.vert", "fish_fin.vert", "fish.frag",
                 "line.vert", "line.frag", "marker.vert", "marker.frag"):
        assert read_shader_file(name).startswith("#version 330 core\n")


def test_include_is_spliced_with_line_directives_and_defines_follow_version():
    source = shader_source("fish.frag", {"EXTRA_FLAG": 1})
    lines = source.text.split("\n")
    assert lines[0] == "#version 330 core"
    assert lines[1] == "#define EXTRA_FLAG 1"
    assert "#include" not in source.text
    assert "vec4 water_view(vec3 p)" in source.text  # from lighting.glsl
    assert "uniform Frame" in source.text  # generated from the Python declaration
    assert source.files == ("fish.frag", "frame_block.glsl", "lighting.glsl")
    # Each splice is announced with "#line 1 <file index>" and followed by a return.
    assert "#line 1 1" in lines and "#line 1 2" in lines


def test_missing_file_and_version_and_cycle_are_reported():
    with pytest.raises(ShaderError, match="no_such.frag"):
        read_shader_file("no_such.frag")
    register_generated("test_no_version.vert", "void main() {}\n")
    with pytest.raises(ShaderError, match="test_no_version.vert: the first line must be"):
        shader_source("test_no_version.vert")
    register_generated("test_cycle_a.glsl", '#include "test_cycle_b.glsl"\n')
    register_generated("test_cycle_b.glsl", '#include "test_cycle_a.glsl"\n')
    register_generated("test_cycle.vert", '#version 330 core\n#include "test_cycle_a.glsl"\n')
    with pytest.raises(ShaderError, match="cycle test_cycle.vert -> test_cycle_a.glsl"):
        shader_source("test_cycle.vert")
    register_generated("test_missing_include.vert", '#version 330 core\n\n#include "nope.glsl"\n')
    with pytest.raises(ShaderError, match=r"test_missing_include.vert:3: cannot include"):
        shader_source("test_missing_include.vert")


def test_compile_error_names_the_file_and_line(ctx):
    register_generated(
        "test_broken.frag",
        '#version 330 core\n#include "frame_block.glsl"\nout vec4 c;\n'
        "void main() { c = vec4(x); }\n",
    )
    with pytest.raises(ShaderError) as info:
        create_program(ctx, "line.vert", "test_broken.frag")
    message = str(info.value)
    assert "\n" not in message
    assert "line.vert + test_broken.frag" in message
    assert "test_broken.frag:4" in message  # the source line, mapped back through the include


def test_missing_attribute_is_reported(ctx):
    with pytest.raises(ShaderError, match="in_no_such_thing missing after linking"):
        create_program(ctx, "line.vert", "line.frag", attributes=(attr.POSITION,
                                                                   "in_no_such_thing"))


def test_frame_block_layout_is_std140_and_matches_gl(ctx):
    dtype = FRAME.dtype
    # std140 by hand: a mat4 (64 bytes), eight vec4s, a vec2 at 192, floats at 200 and 204,
    # three vec4s at 208, 224 and 240, the block rounded up to 16 bytes.
    assert dtype.fields["view_projection"][1] == 0
    assert dtype.fields["camera"][1] == 64
    assert dtype.fields["tank_upper"][1] == 64 + 16 * 7
    assert dtype.fields["viewport"][1] == 192
    assert dtype.fields["depth_darkening"][1] == 200
    assert dtype.fields["time_s"][1] == 204
    assert dtype.fields["caustic_a"][1] == 208
    assert dtype.fields["caustic_b"][1] == 224
    assert dtype.fields["water_shallow"][1] == 240
    assert dtype.itemsize == 256
    program = create_program(ctx, "tank.vert", "tank.frag")
    assert program["Frame"].size == dtype.itemsize


def test_pack_transposes_matrices_to_column_major():
    matrix = np.arange(16, dtype=np.float64).reshape(4, 4)
    values = {field: np.zeros(4) for _, field in FRAME.fields}
    values.update(view_projection=matrix, viewport=np.zeros(2), depth_darkening=0.0, time_s=0.0)
    packed = np.frombuffer(FRAME.pack(**values), dtype=np.float32)
    # GLSL reads column 0 first: matrix[0, 0], matrix[1, 0], ...
    assert np.array_equal(packed[:4], matrix[:, 0])
    with pytest.raises(KeyError, match="missing"):
        FRAME.pack(camera=np.zeros(4))

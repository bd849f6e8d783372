"""The command line as a whole: every complaint is one line with exit status 2."""

from __future__ import annotations

import subprocess
import sys
import time

import pytest

from aquarium.cli import main
from aquarium.commands._notice import first_start_notice


@pytest.mark.parametrize(
    ("argv", "expected"),
    [
        (["nope"], "invalid choice: 'nope'"),
        (["render"], "required: --out"),
        (["render", "--out", "x.png", "--bogus"], "unrecognized arguments: --bogus"),
        (["segment"], "required: POSES.csv, --out"),
        (["swim", "--fps", "5", "--out", "x.csv"], "--fps: must be between 10 and 240, got 5"),
    ],
)
def test_mistakes_are_one_line_with_exit_2(argv, expected, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as info:
        code = main(argv)
        raise SystemExit(code)
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert expected in err
    assert err.count("\n") == 1
    assert list(tmp_path.iterdir()) == []


def test_help_lists_every_command(capsys):
    with pytest.raises(SystemExit):
        main(["--help"])
    out = capsys.readouterr().out
    for name in ("render", "model", "swim", "segment", "synth"):
        assert name in out


# What the parsers must not load: the motion's kernels (and their first compile), the GL, the
# window, the extractor's OpenCV and scipy, the body model.
HEAVY_MODULES = ("numba", "aquarium.motion.scheduler", "moderngl", "glfw", "imgui_bundle",
                 "cv2", "scipy", "aquarium.render.scene", "aquarium.body.model")


def test_building_the_command_line_loads_nothing_heavy():
    # `aquarium --help` and every command's parser stay quick: the commands import what they
    # run when they run.
    code = ("import sys; from aquarium.cli import build_parser; build_parser(); "
            f"print([m for m in {HEAVY_MODULES!r} if m in sys.modules])")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert out.strip() == "[]"


@pytest.mark.parametrize("package", ["aquarium.render", "aquarium.body"])
def test_the_packages_public_names_are_their_modules_objects(package):
    # The packages import their public names when first asked for (aquarium.lazy_exports).
    code = (f"import importlib, sys; p = importlib.import_module({package!r}); "
            "homes = p._HOMES; "
            "same = all(getattr(p, n) is getattr(importlib.import_module(h), n) "
            "for n, h in homes.items()); "
            "listed = set(homes) <= set(dir(p)) and sorted(homes) == p.__all__; "
            "print(same, listed)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert out.split() == ["True", "True"]
    missing = subprocess.run([sys.executable, "-c", f"import {package} as p; p.no_such_name"],
                             capture_output=True, text=True)
    assert missing.returncode != 0 and "has no attribute 'no_such_name'" in missing.stderr


def test_a_slow_start_says_why_and_a_quick_one_says_nothing(capsys):
    # The block outlasts the notice's delay tenfold, so the timer has long fired.
    with first_start_notice(after_s=0.05, message="compiling"):
        time.sleep(0.5)
    assert capsys.readouterr().err == "compiling\n"
    with first_start_notice(after_s=0.2, message="compiling"):
        pass
    time.sleep(0.4)  # past the delay: a timer not cancelled would have printed by now
    assert capsys.readouterr().err == ""

"""The wheel's package list in pyproject.toml names every package directory of the source tree.

setuptools is given an explicit list (shaders/ and assets/ are mapped into the package from
beside it), so a new subpackage that is not added there would be missing from the wheel.
"""

import tomllib
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def test_every_package_directory_is_listed():
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    mapped = {name: ROOT / folder for name, folder in config["package-dir"].items()}
    found = {
        ".".join(init.parent.relative_to(ROOT).parts)
        for init in (ROOT / "aquarium").rglob("__init__.py")
    }
    found |= {name for name, folder in mapped.items() if (folder / "__init__.py").is_file()}
    assert set(config["packages"]) == found


def test_data_folders_hold_what_the_package_data_patterns_ship():
    config = tomllib.loads((ROOT / "pyproject.toml").read_text())["tool"]["setuptools"]
    for name, folder in config["package-dir"].items():
        patterns = config["package-data"][name]
        data = {p.name for p in (ROOT / folder).iterdir() if p.suffix != ".py"}
        shipped = {p.name for pattern in patterns for p in (ROOT / folder).glob(pattern)}
        assert data == shipped, f"{folder}: files not matched by package-data {patterns}"

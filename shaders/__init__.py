"""GLSL files, one per stage, loaded by name through :mod:`aquarium.render.shaders`.

This folder ships inside the wheel as the package ``aquarium.shaders`` (pyproject.toml).
"""

"""Data the package ships (the default segment library), found through importlib.resources.

This folder ships inside the wheel as the package ``aquarium.assets`` (pyproject.toml).
"""

"""Single source of the package version (read by hatchling and by the code)."""

__version__ = "0.1.0"

"""The package version (one place, read by the emitter and the package)."""

__version__ = "0.1.0"

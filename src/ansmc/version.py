"""The package version, importable from any layer (``ansmc/__init__`` loads the robot)."""

__version__ = "0.1.0"

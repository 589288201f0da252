"""The installed package version."""

from importlib.metadata import PackageNotFoundError, version

try:
    __version__ = version("slosh")
except PackageNotFoundError:  # running from a source tree that was never installed
    __version__ = "0+unknown"

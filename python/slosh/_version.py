"""The installed package version."""

from importlib.metadata import PackageNotFoundError, version

DISTRIBUTION = "slosh-mps"
"""The distribution that installs the `slosh` module (pyproject.toml's name): what pip installs and
what its metadata is read by."""

try:
    __version__ = version(DISTRIBUTION)
except PackageNotFoundError:  # running from a source tree that was never installed
    __version__ = "0+unknown"

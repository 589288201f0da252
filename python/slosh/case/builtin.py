"""The built-in cases: the case files the package carries, named by their stem (`slosh cases`).

The package's `cases/` folder holds `default.yaml`, the example `slosh run` runs without a case,
and a copy of every file in the repository's `cases/`, so that an installation without the source
tree has them. maturin's `include` cannot put files from outside `python/` into the package, and a
link does not survive a wheel, so they are copies; a test keeps them identical.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from importlib import resources
from importlib.resources.abc import Traversable
from pathlib import Path

import yaml

from ..errors import CaseError, OutputError

DEFAULT = "default"
"""The built-in case `slosh run` runs without a case."""
SUFFIX = ".yaml"


def _folder() -> Traversable:
    return resources.files("slosh") / "cases"


def builtin_names() -> list[str]:
    """The built-in cases' names, sorted."""
    return sorted(f.name.removesuffix(SUFFIX) for f in _folder().iterdir() if f.name.endswith(SUFFIX))


def _listing() -> str:
    return f"the built-in cases are {', '.join(builtin_names())} (`slosh cases` describes them)"


def _builtin(name: str) -> Traversable:
    """The file of the built-in case `name`; CaseError naming it, and listing the built-in ones, where there is none."""
    if name not in builtin_names():
        raise CaseError(name, [("NAME", f"no built-in case of that name; {_listing()}")])
    return _folder() / f"{name}{SUFFIX}"


def builtin_title(name: str) -> str:
    """The built-in case's one-line description: its `name` field."""
    return str(yaml.safe_load(_builtin(name).read_text(encoding="utf-8")).get("name", ""))


@contextmanager
def builtin_path(name: str) -> Iterator[Path]:
    """The built-in case `name` as a file on disk while the context lasts (see `_builtin`)."""
    with resources.as_file(_builtin(name)) as path:
        yield path


def builtin_named(argument: Path) -> str | None:
    """The built-in case a command's CASE argument names, or None where it is a path to read.

    A file by that name comes first; a built-in name comes before a folder of that name (a run's
    `--out` is often named after its case). CaseError, listing the built-in cases, where the
    argument is neither a file, a folder nor a built-in name."""
    if argument.is_file():
        return None
    if str(argument) in builtin_names():
        return str(argument)
    if argument.exists():
        return None  # a folder or a device: reading it says what it is
    raise CaseError(str(argument), [("CASE", f"no such file, and no built-in case of that name; {_listing()}")])


def copy_builtin(name: str, folder: Path, overwrite: bool = False) -> Path:
    """Write the built-in case `name` into `folder` (made if absent) as NAME.yaml, to edit; returns its
    path. OutputError where `folder` is not one, the file exists and `overwrite` is not set, or it
    cannot be written."""
    text = _builtin(name).read_bytes()
    target = folder / f"{name}{SUFFIX}"
    if folder.exists() and not folder.is_dir():
        raise OutputError(f"{folder} is not a folder")
    if (target.exists() or target.is_symlink()) and not overwrite:
        raise OutputError(f"{target} exists; give --overwrite to replace it")
    try:
        folder.mkdir(parents=True, exist_ok=True)
        target.write_bytes(text)
    except OSError as e:
        raise OutputError(f"cannot write {target} ({e.strerror or e})") from None
    return target

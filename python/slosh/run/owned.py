"""The files slosh writes into a run directory, so that replacing a run, or its plots or VTK files,
removes those and nothing a user put there.

A run directory is recognised by its run.json: a JSON object with slosh's `version`, `status` and
`case` keys. Every file slosh writes matches one of OWNED's patterns; a directory is removed only once
it is empty.
"""

from __future__ import annotations

import json
from pathlib import Path

from ..errors import OutputError
from .checkpoint import CHECKPOINT_FILE, PREVIOUS_FILE
from .output import CSV_DIR, DIAGNOSTICS_STEM, PARTS_DIR, PLOTS_DIR, PROBES_FILE, RUN_FILE, SNAPSHOTS_DIR, VTK_DIR

PLOT_FILES = ("*.png", "snapshots/[0-9]*.png", "snapshots.gif", "snapshots.mp4")
"""What `slosh plot` writes under plots/: its figures (each named after its content), the particle
images and their movie."""
VTK_FILES = (
    "[0-9]*.vtu", "particles.pvd", "*.partial", ".particles.pvd",
    *(f for part in ("fluid", "walls") for f in (f"{part}/[0-9]*.vtu", f"{part}.pvd", f".{part}.pvd")),
)  # fmt: skip
"""What the ParaView export writes under vtk/: the series of every particle, of the fluid and of the
walls (a `.<name>.pvd` is one being rewritten)."""
CSV_FILES = ("probes.csv", "probes.json", "probes.json.partial", "snapshots/[0-9]*.csv")
"""What `slosh export --csv` writes under csv/."""
OWNED = (
    RUN_FILE, f"{RUN_FILE}.partial", PROBES_FILE, f"{PROBES_FILE}.partial", f"{DIAGNOSTICS_STEM}.parquet",
    f"{DIAGNOSTICS_STEM}.parquet.partial", CHECKPOINT_FILE, f"{CHECKPOINT_FILE}.partial", PREVIOUS_FILE,
    f"{PREVIOUS_FILE}.partial", "analysis.json", "analysis.json.partial", "motion_table.csv", f"{PARTS_DIR}/part-*", f"{DIAGNOSTICS_STEM}.parts/part-*",
    f"{SNAPSHOTS_DIR}/[0-9]*.parquet", f"{SNAPSHOTS_DIR}/[0-9]*.partial",
    *(f"{VTK_DIR}/{p}" for p in VTK_FILES), *(f"{PLOTS_DIR}/{p}" for p in PLOT_FILES),
    *(f"{CSV_DIR}/{p}" for p in CSV_FILES),
)  # fmt: skip
"""Glob patterns, relative to the run directory, of every file a run and its plots and exports write."""
RUN_KEYS = ("version", "status", "case")


def holds_run(path: Path) -> bool:
    """Whether `path` holds a slosh run: a run.json that is a JSON object with slosh's keys."""
    try:
        record = json.loads((path / RUN_FILE).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return False
    return isinstance(record, dict) and all(key in record for key in RUN_KEYS)


def remove_owned(root: Path, patterns: tuple[str, ...]) -> None:
    """Remove the files under `root` that match `patterns`, then the directories they leave empty."""
    folders = set()
    for pattern in patterns:
        for path in root.glob(pattern):
            if path.is_file() or path.is_symlink():
                path.unlink()
                folders.update(p for p in path.parents if root in p.parents)
    for folder in sorted(folders, key=lambda p: len(p.parts), reverse=True):
        if folder.is_dir() and not any(folder.iterdir()):
            folder.rmdir()


def fresh_folder(folder: Path, patterns: tuple[str, ...]) -> Path:
    """`folder`, made if absent, emptied of the files an earlier export wrote there (`patterns`; a
    user's own files are kept)."""
    if folder.is_dir():
        remove_owned(folder, patterns)
    folder.mkdir(parents=True, exist_ok=True)
    return folder


def claim_output(out_dir: Path, overwrite: bool) -> bool:
    """Make `out_dir` ready for a new run: create it if absent; an empty folder is used as it is; a
    folder holding a slosh run is replaced (its files only, see OWNED) with `overwrite`, and refused
    without; any other folder, a file, or a path that cannot be made is refused. Returns whether an
    earlier run was replaced. Raises OutputError naming the folder and the reason."""
    if out_dir.exists() and not out_dir.is_dir():
        raise OutputError(f"--out {out_dir}: is a file, not a folder")
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise OutputError(f"--out {out_dir}: cannot be made ({e.strerror or e})") from None
    if not any(out_dir.iterdir()):
        return False
    if not holds_run(out_dir):
        raise OutputError(
            f"--out {out_dir}: the folder is not empty and holds no slosh run; choose an empty or new folder"
        )
    if not overwrite:
        raise OutputError(f"--out {out_dir}: holds an earlier run; pass --overwrite to replace it")
    remove_owned(out_dir, OWNED)
    return True

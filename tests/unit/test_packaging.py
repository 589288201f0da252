"""What pip installs (issue 20): the distribution `slosh-mps` (`slosh` on the package index is another
project) with the `slosh` module and command, Dask only in the `sweep` extra, which the `test` extra
takes in, and the version read from that distribution's metadata."""

from __future__ import annotations

import os
import re
import subprocess
import sys
import tomllib
from pathlib import Path

from slosh._version import DISTRIBUTION

ROOT = Path(__file__).resolve().parents[2]
PROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]


def requirement_names(requirements: list[str]) -> list[str]:
    return [re.match(r"[A-Za-z0-9._-]+(\[[^]]*\])?", r).group(0) for r in requirements]


def test_the_distribution_is_slosh_mps_with_the_slosh_command():
    assert PROJECT["name"] == DISTRIBUTION == "slosh-mps"
    assert PROJECT["scripts"] == {"slosh": "slosh.cli:main"}


def test_dask_is_the_sweep_extra_which_the_test_extra_takes_in():
    extras = PROJECT["optional-dependencies"]
    assert not any(name.startswith("dask") for name in requirement_names(PROJECT["dependencies"]))
    assert requirement_names(extras["sweep"]) == ["dask[distributed]"]
    assert f"{DISTRIBUTION}[sweep]" in requirement_names(extras["test"])


def test_the_readmes_test_line_is_unchanged():
    # .ci/run runs the second line of the README's first code block.
    block = (ROOT / "README.md").read_text(encoding="utf-8").split("```sh\n", 1)[1].split("```", 1)[0]
    assert block.splitlines()[1] == 'pip install ".[test]" && cargo test --release && pytest'


def test_the_version_is_the_slosh_mps_distributions(tmp_path):
    # A distribution's metadata found first on the path: the version slosh reports must be its.
    info = tmp_path / "slosh_mps-9.8.7.dist-info"
    info.mkdir()
    (info / "METADATA").write_text(f"Metadata-Version: 2.1\nName: {DISTRIBUTION}\nVersion: 9.8.7\n")
    path = os.pathsep.join(filter(None, [str(tmp_path), os.environ.get("PYTHONPATH")]))
    result = subprocess.run(
        [sys.executable, "-m", "slosh", "--version"],
        cwd=tmp_path, capture_output=True, text=True, env=os.environ | {"PYTHONPATH": path}, timeout=120,
    )  # fmt: skip
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == "slosh 9.8.7"

"""An installation without the `sweep` extra (issue 20): every command but `slosh sweep` works, and
`slosh sweep` exits 2 with one line that gives the command installing Dask, no traceback, and makes
no sweep directory."""

from __future__ import annotations

import subprocess
import sys

from helpers import MINIMAL_CASE

# Dask's absence: a None in sys.modules makes `import dask` and `import distributed` fail.
WITHOUT_DASK = """\
import sys
sys.modules["dask"] = None
sys.modules["distributed"] = None
from slosh.cli import main
raise SystemExit(main(sys.argv[1:]))
"""


def slosh_without_dask(*args: str, cwd) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-c", WITHOUT_DASK, *args], cwd=cwd, capture_output=True, text=True, timeout=300
    )


def test_sweep_without_dask_exits_2_with_the_command_that_installs_it(write_case, tmp_path):
    case = write_case(MINIMAL_CASE)
    result = slosh_without_dask("sweep", str(case), "--vary", "time.end_s=0.01,0.02", "--out", "s", cwd=tmp_path)
    assert result.returncode == 2, result.stderr
    assert "Traceback" not in result.stderr
    lines = result.stderr.splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith("error: slosh sweep needs dask.distributed"), lines
    assert lines[0].endswith('install it with pip install "slosh-mps[sweep]"'), lines
    assert not (tmp_path / "s").exists()


def test_the_other_commands_need_no_dask(write_case, tmp_path):
    case = write_case(MINIMAL_CASE)
    for args in (("check", str(case)), ("modes", str(case)), ("sweep", "--help")):
        result = slosh_without_dask(*args, cwd=tmp_path)
        assert result.returncode == 0, (args, result.stderr)

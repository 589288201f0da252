"""Bad files and arguments fed through the command line exit 2 with the file, the field and the
reason, and no traceback (issue 19, item 8). The checkpoint's own are in test_resume_safety.py, an
--out that is a file in test_output_safety.py."""

from __future__ import annotations

import json

import pytest
from helpers import MINIMAL_CASE, run_slosh


def no_traceback(result, *words: str) -> None:
    assert result.returncode == 2, result.stderr
    assert "Traceback" not in result.stderr and all(w in result.stderr for w in words), result.stderr


@pytest.mark.parametrize(
    ("record", "words"),
    [
        ([1, 2], ("run.json: not a slosh run record", "not list")),
        ({"status": "completed", "case": {}, "case_file": 3}, ("run.json: case_file: must be a string",)),
        ({"status": "completed", "case": [], "case_file": "x.yaml"}, ("run.json: case: must be an object",)),
    ],
    ids=["a list", "case_file a number", "case a list"],
)
def test_a_run_json_that_is_not_a_runs_record_exits_2(tmp_path, record, words):
    run_dir = tmp_path / "r"
    run_dir.mkdir()
    (run_dir / "run.json").write_text(json.dumps(record))
    for args in (
        ("analyze", str(run_dir)),
        ("plot", str(run_dir)),
        ("vtk", str(run_dir)),
        ("run", "--resume", str(run_dir)),
    ):
        no_traceback(run_slosh(*args, cwd=tmp_path), *words)


def test_a_case_file_that_is_not_utf8_exits_2(tmp_path):
    case = tmp_path / "case.yaml"
    case.write_bytes(MINIMAL_CASE.replace("small tank", "small tank \xff").encode("latin-1"))
    for command in ("run", "check"):
        no_traceback(run_slosh(command, str(case), cwd=tmp_path), f"{case}: file: not UTF-8 text")


def test_a_motion_table_with_a_huge_field_exits_2(write_case, tmp_path):
    (tmp_path / "big.csv").write_text("t_s,x_m\n0," + "1" * 140_000 + "\n1,0\n")
    case = write_case(MINIMAL_CASE + "motion:\n  - {dof: table, file: big.csv}\n")
    no_traceback(run_slosh("check", str(case), cwd=tmp_path), "motion.0", "not a CSV table of numbers")


def test_a_scheduler_of_another_transport_exits_2(write_case, tmp_path):
    case = write_case(MINIMAL_CASE)
    result = run_slosh(
        "sweep", str(case), "--vary", "time.end_s=0.01,0.02", "--scheduler", "ucx://127.0.0.1:8786", "--out", "s",
        cwd=tmp_path,
    )  # fmt: skip
    no_traceback(result, "--scheduler ucx://127.0.0.1:8786", "transport is not supported")


@pytest.mark.slow
def test_a_truncated_point_summary_exits_2_naming_it(write_case, tmp_path):
    case = write_case(MINIMAL_CASE)
    args = ("sweep", str(case), "--vary", "time.end_s=0.2,0.25", "--workers", "1", "--out", "s")
    first = run_slosh(*args, cwd=tmp_path, timeout=300)
    assert first.returncode == 0, first.stderr
    summary = next((tmp_path / "s" / "points").glob("*/point.json"))
    summary.write_text(summary.read_text()[:20])
    no_traceback(
        run_slosh(*args, cwd=tmp_path, timeout=300), f"{summary.relative_to(tmp_path)}: cannot be read", "remove it"
    )


@pytest.mark.parametrize(
    ("extra", "words"),
    [
        ((), ("a plain tcp:// scheduler off this machine", "--insecure")),
        (("--tls-ca-file", "ca.pem"), ("--tls-ca-file, --tls-cert and --tls-key go together",)),
    ],
    ids=["plain tcp off the loopback", "half the TLS files"],
)
def test_a_scheduler_anyone_could_reach_is_refused(write_case, tmp_path, extra, words):
    # Dask pickles its tasks: whoever reaches a plain scheduler runs code as the sweep's user (issue 19, item 11).
    case = write_case(MINIMAL_CASE)
    address = "tcp://10.1.2.3:8786" if not extra else "tls://10.1.2.3:8786"
    result = run_slosh("sweep", str(case), "--vary", "time.end_s=0.2,0.3", "--scheduler", address, *extra, cwd=tmp_path)
    no_traceback(result, *words)


def test_a_reader_that_stops_early_gets_no_broken_pipe_traceback(tmp_path):
    # Issue 20: `slosh modes ... | head` ended in a BrokenPipeError traceback.
    import subprocess
    import sys

    from helpers import CASES

    command = [sys.executable, "-m", "slosh", "modes", str(CASES / "three_layer_roll.yaml"), "--modes", "500"]
    with subprocess.Popen(command, cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE) as process:
        assert process.stdout is not None and process.stderr is not None
        process.stdout.readline()
        process.stdout.close()
        stderr = process.stderr.read().decode()
        assert process.wait(timeout=60) == 0 and "Traceback" not in stderr, stderr

"""`slosh run --out`, `slosh plot`, `slosh vtk` and `slosh export` never remove a file slosh did not
write (issue 19, item 1): a folder that is not empty and holds no run is refused, an earlier run is
replaced only with --overwrite, and replacing a run, its plots, its VTK or its CSV files removes
slosh's files only."""

from __future__ import annotations

from pathlib import Path

from helpers import MINIMAL_CASE, run_slosh


def test_a_folder_with_files_of_its_own_is_refused_and_kept(write_case, tmp_path):
    case = write_case(MINIMAL_CASE)
    out = tmp_path / "d"
    (out / "plots").mkdir(parents=True)
    (out / "plots" / "fig.png").write_text("x")
    result = run_slosh("run", str(case), "--end-time", "0.05", "--out", str(out), cwd=tmp_path)
    assert result.returncode == 2 and "Traceback" not in result.stderr
    assert f"--out {out}" in result.stderr and "holds no slosh run" in result.stderr
    assert (out / "plots" / "fig.png").read_text() == "x"
    assert sorted(p.name for p in out.iterdir()) == ["plots"]


def test_an_earlier_run_is_replaced_only_with_overwrite_and_only_its_files(write_case, tmp_path):
    case = write_case(MINIMAL_CASE)
    out = tmp_path / "d"
    first = run_slosh("run", str(case), "--end-time", "0.05", "--out", str(out), cwd=tmp_path)
    assert first.returncode == 0, first.stderr
    (out / "notes.txt").write_text("mine")
    (out / "snapshots" / "keep.txt").write_text("mine too")
    again = run_slosh("run", str(case), "--end-time", "0.05", "--out", str(out), cwd=tmp_path)
    assert again.returncode == 2 and "holds an earlier run; pass --overwrite" in again.stderr
    assert "Traceback" not in again.stderr
    replaced = run_slosh("run", str(case), "--end-time", "0.03", "--out", str(out), "--overwrite", cwd=tmp_path)
    assert replaced.returncode == 0, replaced.stderr
    assert f"replacing the earlier run in {out} (--overwrite)" in replaced.stderr
    assert (out / "notes.txt").read_text() == "mine" and (out / "snapshots" / "keep.txt").read_text() == "mine too"
    assert '"end_s": 0.03' in (out / "run.json").read_text()


def test_plot_vtk_and_export_keep_a_users_files_in_their_folders(write_case, tmp_path):
    case = write_case(MINIMAL_CASE)
    out = tmp_path / "d"
    assert run_slosh("run", str(case), "--end-time", "0.05", "--out", str(out), cwd=tmp_path).returncode == 0
    folders = ("plots", "vtk", "vtk/walls", "csv", "csv/snapshots")
    for folder in folders:
        (out / folder).mkdir()
        (out / folder / "mine.txt").write_text("x")
    commands = (["plot"], ["vtk"], ["export", "--csv", "--snapshots"])
    for command in commands * 2:  # twice: the second replaces the first's files
        result = run_slosh(command[0], str(out), *command[1:], cwd=tmp_path)
        assert result.returncode == 0, result.stderr
    assert all((out / folder / "mine.txt").read_text() == "x" for folder in folders)
    assert (out / "plots" / "pressures.png").is_file() and (out / "vtk" / "particles.pvd").is_file()
    assert (out / "vtk" / "walls" / "000000.vtu").is_file() and (out / "csv" / "snapshots" / "000000.csv").is_file()
    again = run_slosh("run", str(case), "--end-time", "0.03", "--out", str(out), "--overwrite", cwd=tmp_path)
    assert again.returncode == 0, again.stderr
    for folder in folders:  # the run's own files went with --overwrite, the user's stayed
        assert sorted(p.name for p in (out / folder).iterdir() if p.is_file()) == ["mine.txt"]


def test_an_out_that_is_a_file_or_under_one_is_refused(write_case, tmp_path):
    case = write_case(MINIMAL_CASE)
    (tmp_path / "f").write_text("x")
    # /proc takes no new folder, even from root.
    cases = ((tmp_path / "f", "is a file, not a folder"), (tmp_path / "f" / "d", "cannot be made"),
             (Path("/proc/slosh-out"), "cannot be made"))  # fmt: skip
    for out, reason in cases:
        result = run_slosh("run", str(case), "--end-time", "0.05", "--out", str(out), cwd=tmp_path)
        assert result.returncode == 2 and reason in result.stderr and "Traceback" not in result.stderr
    assert (tmp_path / "f").read_text() == "x"

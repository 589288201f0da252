"""Running a case: the runner, its checkpoints, output folder, probes, diagnostics, progress and ParaView files."""

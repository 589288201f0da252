"""Read a run's probe log with pandas and write it as CSV with units in the header.

    python examples/read_probes.py RUN_DIR

Prints each column's unit and range, and writes RUN_DIR/probes.csv. The units, the probes'
descriptions, the frame and the motion formula are in the Parquet file's metadata.
With polars instead: `polars.read_parquet(path)`; the metadata is read the same way below.
"""

import json
import sys
from pathlib import Path

import pandas as pd
import pyarrow.parquet as pq

run_dir = Path(sys.argv[1])
path = run_dir / "probes.parquet"
probes = pd.read_parquet(path)
metadata = pq.read_schema(path).metadata
units = json.loads(metadata[b"units"])
print(f"{len(probes)} samples, t = {probes['t_s'].iloc[0]:g} to {probes['t_s'].iloc[-1]:g} s")
print(f"frame: {metadata[b'frame'].decode()}")
print(f"motion: {metadata[b'motion'].decode()}")
for name in probes.columns:
    print(f"{name:>16} [{units[name]}]: {probes[name].min():.6g} to {probes[name].max():.6g}")

csv = run_dir / "probes.csv"
probes.rename(columns=lambda name: f"{name} [{units[name]}]").to_csv(csv, index=False)
print(f"wrote {csv}")

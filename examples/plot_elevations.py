"""Plot the elevation probes of a run against time, in mm, into a PNG.

    python examples/plot_elevations.py RUN_DIR [OUT.png]

Elevation probes are those whose unit is m and whose description says kind: elevation
(front probes are in m too); the default output is RUN_DIR/elevations.png.
"""

import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # files only, no window
import matplotlib.pyplot as plt
import pandas as pd
import pyarrow.parquet as pq

run_dir = Path(sys.argv[1])
out = Path(sys.argv[2]) if len(sys.argv) > 2 else run_dir / "elevations.png"
path = run_dir / "probes.parquet"
probes = pd.read_parquet(path)
described = json.loads(pq.read_schema(path).metadata[b"probes"])
elevations = [name for name, d in described.items() if d.get("kind") == "elevation"]

fig, ax = plt.subplots(figsize=(8, 4), dpi=100)
for name in elevations:
    samples = probes[["t_s", name]].dropna()  # a probe with its own interval_s is null between its samples
    ax.plot(samples["t_s"], 1e3 * samples[name], label=name)
ax.set_xlabel("t (s)")
ax.set_ylabel("elevation (mm)")
ax.legend()
ax.grid(alpha=0.3)
fig.tight_layout()
fig.savefig(out)
print(f"wrote {out}")

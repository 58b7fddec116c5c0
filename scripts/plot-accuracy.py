#!/usr/bin/env python3
"""Plot error against wall time from the CSV of `sphyrna bench` (one line per case)."""
import csv
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

src, dst = sys.argv[1], sys.argv[2]
rows = list(csv.DictReader(open(src), delimiter=";"))
fig, ax = plt.subplots(figsize=(6, 4))
for case in sorted({r["case"] for r in rows}):
    rs = sorted((r for r in rows if r["case"] == case), key=lambda r: float(r["wall_s"]))
    ax.loglog([float(r["wall_s"]) for r in rs], [float(r["error"]) for r in rs], "o-",
              label=f"{case} ({rs[0]['metric']})")
    for r in rs:
        ax.annotate(f"dp={r['dp']}", (float(r["wall_s"]), float(r["error"])), fontsize=7)
ax.set_xlabel("wall time [s]")
ax.set_ylabel("relative error")
ax.grid(True, which="both", alpha=0.3)
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(dst, dpi=120)
print(dst)

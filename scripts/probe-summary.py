#!/usr/bin/env python3
"""Each fluid-kernel launch's device time and SM clock from a run of kernels built with
-DSPHYRNA_CLOCK_PROBE (cuda/sph.cu): lines "probe BLOCK SM START_NS END_NS CYCLES" from thread
0 of the first and last blocks. A launch's span is its last block's end less its first
block's start (%globaltimer); a block's clock is its clock64 cycles over its own time.

Usage: scripts/probe-summary.py RUN_STDOUT [LABEL [A:B]]   (A:B: also print launches A to B-1,
counted from 0, e.g. the ones a profiler serialised)
"""
import statistics as st
import sys

rows = []
for line in open(sys.argv[1], errors="replace"):
    f = line.split()
    if len(f) == 6 and f[0] == "probe":
        rows.append(tuple(int(x) for x in f[1:]))
label = sys.argv[2] if len(sys.argv) > 2 else sys.argv[1]
firsts = sorted(r for r in rows if r[0] == 0)
lasts = sorted((r for r in rows if r[0] != 0), key=lambda r: r[2])
spans, mhz = [], []
for a in firsts:
    # the last block of this launch: the first last-block line that starts after block 0
    b = next((r for r in lasts if r[2] >= a[2]), None)
    if b is None:
        continue
    spans.append((b[3] - a[2]) * 1e-6)
for r in rows:
    if r[3] > r[2]:
        mhz.append(r[4] / (r[3] - r[2]) * 1e3)
if not spans:
    sys.exit(f"{label}: no probe lines")
n = len(spans)
q = lambda xs, k: sorted(xs)[min(len(xs) - 1, int(k * len(xs)))]
print(f"{label}: {n} launches; span ms median {st.median(spans):.3f}, first 5 {[round(x, 3) for x in spans[:5]]}, "
      f"last 5 {[round(x, 3) for x in spans[-5:]]}; sum {sum(spans):.1f} ms")
if len(sys.argv) > 3:
    a, b = (int(x) for x in sys.argv[3].split(":"))
    print(f"{label}: launches {a} to {b - 1}: {[round(x, 3) for x in spans[a:b]]} ms")
print(f"{label}: block clock MHz median {st.median(mhz):.0f}, 5 % {q(mhz, 0.05):.0f}, 95 % {q(mhz, 0.95):.0f}")

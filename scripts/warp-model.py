#!/usr/bin/env python3
"""Warp-level cost model of the GPU pair loop (cuda/sph.cu for_neighbours), no GPU needed.

Particles on a jittered lattice of spacing dp (the interior of a dam break), sorted by cell
(x fastest) as the GPU sorts them; warps of 32 consecutive particles. A warp runs the row
loop of each lane in lock step: a row costs ROW instructions, each iteration of the
candidate loop costs CAND for the whole warp and, when any active lane's candidate is a
neighbour, BODY more (the pair body; lanes without a neighbour idle through it). CAND and
BODY are the miss and pair-body counts of scripts/sass-count.sh. Printed: candidates and
neighbours per particle, the lane use of the candidate loop and of the body, and the
warp-instructions per particle, against the ideal without divergence, for:
  lockstep  the shipped loop;
  buffered  each lane holds up to S neighbours in registers, the warp runs the body when T
            lanes hold one (a lane with a full buffer stops searching);
  whilewhile  each lane searches to its next neighbour, then the warp runs the body once;
  walkflush   cuda/sph.cu for_neighbours_buffered: a walk without branches, WALK instructions
            a candidate, keeps each neighbour in one of the lane's SLOTS slots; a lane whose
            free slots might not hold its next row, and every lane at the end of the list,
            runs the body over its slots, FLUSH instructions a neighbour (the warp as long
            as its longest flush); WALK and FLUSH from scripts/sass-count.sh on a _buf kernel;
  warpflush   the same with the flush taken by the whole warp (a vote) whenever one lane's
            free slots might not hold its next row: each lane runs the body over its own
            slots, the warp as long as the fullest lane (cuda/sph.cu since the sixteenth
            session; in 2-D the slots seldom fill before the end, and it equals walkflush).
  warppp      a warp a particle (not built; a design to count before building it): the lanes
            compute the particle's row bounds side by side (one ROW), scan the row lengths and
            pack the rows that are not empty (SCAN instructions), then walk its candidates 32 at
            a time as one list (each lane one candidate, coalesced), at CAND + MAP + QUEUE a
            warp-iteration: MAP finds the lane's row (a vote of the rows that start in the
            iteration, a popcount, the row's offsets by shuffle), QUEUE ballots the neighbours
            into a ring queue in shared memory; the pair body then runs on 32 queued pairs at
            once (BODY + QBODY, the queue read), fully used but for the last round; at the
            end the warp reduces its six sums (REDUCE) and runs the particle's own loads and
            EOS once (OWN). Rows and candidates as in lockstep, so the same sums in another order.
Usage: scripts/warp-model.py [--dim 2|3] [--reach R] [--reachx RX] [--launch sorted|sub] [--cand C] [--body B] [--warps N]
                             [--walk W] [--flush F] [--slots S] [--h H] [--clip2d]
                             [--map X] [--queue Q] [--qbody B] [--scan S] [--reduce R] [--own O]
"""
import argparse, math, random

ap = argparse.ArgumentParser()
ap.add_argument('--dim', type=int, default=3)
ap.add_argument('--reach', type=int, default=2, help='cells of 2h/reach, a (2 reach + 1)^d search')
ap.add_argument('--cand', type=float, default=22)
ap.add_argument('--body', type=float, default=76)
ap.add_argument('--row', type=int, default=None, help='instructions per row (default 35 in 3-D, 12 in 2-D)')
ap.add_argument('--warps', type=int, default=30)
ap.add_argument('--walk', type=float, default=18.0, help='walkflush: instructions a candidate')
ap.add_argument('--flush', type=float, default=83.5, help='walkflush: instructions a neighbour')
ap.add_argument('--slots', type=int, default=40, help='walkflush: slots a lane')
ap.add_argument('--map', type=float, default=14, help='warppp: row lookup, instructions a warp-iteration')
ap.add_argument('--queue', type=float, default=6, help='warppp: ballot and queue write, a warp-iteration')
ap.add_argument('--qbody', type=float, default=4, help='warppp: queue read, a body round')
ap.add_argument('--scan', type=float, default=23, help='warppp: scan and packing of the rows, a list')
ap.add_argument('--reduce', type=float, default=60, help='warppp: the six sums reduced over the warp, a particle')
ap.add_argument('--own', type=float, default=30, help="warppp: the particle's own loads and EOS, a particle")
ap.add_argument('--reachx', type=int, default=None, help="3-D: cells of 2h/REACHX along x only (the rows), 2h/REACH across (SPHYRNA_GPU_REACH_X; 4 is the GPU's 3-D default since the twenty-fifth session)")
ap.add_argument('--launch', choices=['sorted', 'sub'], default='sorted', help="the lanes of a warp: 32 consecutive particles of the cell order (sorted, cuda/sph.cu), or of an order by row of cells, then by the particle's lattice place across the row within its cell, then x (sub: SPHYRNA_GPU_LAUNCH_ORDER=1, twenty-fifth session; the model counts instructions, not L1 wavefronts, and on a card sub was 20 %% slower, L1-bound)")
ap.add_argument('--h', type=float, default=None, help='h / dp (default 2.0 in 3-D, 1.41 in 2-D: the bar cases)')
ap.add_argument('--clip2d', action='store_true', help='2-D: clip the rows to the support as in 3-D (measured slower on a card in the twenty-first session, not in cuda/sph.cu)')
a = ap.parse_args()
D3 = a.dim == 3
ROW = a.row if a.row is not None else (35 if D3 else 12)
random.seed(1)
h = a.h if a.h is not None else (2.0 if D3 else 1.41)  # h / dp (default: the bar cases)
R2 = (2 * h) ** 2
L = 2 * h / a.reach
RX = a.reachx or a.reach
LX = 2 * h / RX
nx, ny, nz = (48, 24, 24) if D3 else (160, 1, 160)
pts = [((i + .5) + random.uniform(-.05, .05), ((j + .5) + random.uniform(-.05, .05)) if D3 else 0.,
        (k + .5) + random.uniform(-.05, .05)) for k in range(nz) for j in range(ny) for i in range(nx)]
nc = (int(nx / LX) + 1, int(ny / L) + 1 if D3 else 1, int(nz / L) + 1)
cell = lambda p: (int(p[0] / LX), int(p[1] / L) if D3 else 0, int(p[2] / L))
order = sorted(range(len(pts)), key=lambda i: (cell(pts[i])[2], cell(pts[i])[1], cell(pts[i])[0], i))
P = [pts[i] for i in order]
C = [cell(p) for p in P]
begin = [0] * (nc[0] * nc[1] * nc[2] + 1)
for c in C: begin[c[0] + nc[0] * (c[1] + nc[1] * c[2]) + 1] += 1
for k in range(1, len(begin)): begin[k] += begin[k - 1]
r = a.reach

def rows(i):
    """The candidate range of each row of lane i (None: the row is clipped away)."""
    p, (cx, cy, cz) = P[i], C[i]
    rel = (p[0] - cx * LX, p[1] - cy * L, p[2] - cz * L)
    gap = lambda c, o: max(0., o * L - c, c - (o + 1) * L)
    out = []
    for z in range(max(cz - r, 0), min(cz + r, nc[2] - 1) + 1):
        for y in (range(max(cy - r, 0), min(cy + r, nc[1] - 1) + 1) if D3 else [0]):
            xa, xb = max(cx - RX, 0), min(cx + RX, nc[0] - 1)
            if D3 or a.clip2d:
                g2 = gap(rel[2], z - cz) ** 2 + gap(rel[1], y - cy) ** 2
                if g2 > R2 * 1.0001: out.append(None); continue
                ext = math.sqrt(R2 * 1.0001 - g2)
                xa = max(xa, cx + math.floor((rel[0] - ext) / LX)); xb = min(xb, cx + math.floor((rel[0] + ext) / LX))
            row = nc[0] * (y + nc[1] * z)
            out.append((begin[row + xa], begin[row + xb + 1]))
    return out

def hit(i, j):
    if i == j: return False
    return sum((P[i][k] - P[j][k]) ** 2 for k in range(3)) <= R2

rr_ = (RX, r, r)
inner = [i for i in range(len(P)) if all(rr_[d] <= C[i][d] < nc[d] - rr_[d] for d in ((0, 1, 2) if D3 else (0, 2)))]
inner_set = set(inner)
# warps whose 32 lanes all lie inside (a warp can wrap to the next row of cells, nearer a face)
# The launch order: lane t of the kernel runs particle launch[t].
if a.launch == 'sub':
    sub = lambda i: (int(P[i][1] - C[i][1] * L), int(P[i][2] - C[i][2] * L))
    launch = sorted(range(len(P)), key=lambda i: (C[i][2], C[i][1], sub(i), C[i][0], i))
else:
    launch = list(range(len(P)))
# Interior warps: aligned to 32 in the cell order; in the sub order, whose runs of one row and
# place are shorter than the interior is wide, any 32 consecutive interior lanes of one run.
starts = range(0, len(P) - 31, 32 if a.launch == 'sorted' else 1)
warps = sorted(w for w in starts if all(launch[t] in inner_set for t in range(w, w + 32))
               and (a.launch == 'sorted' or sub(launch[w]) == sub(launch[w + 31])))
random.shuffle(warps); warps = warps[:a.warps]
tot = dict(lockstep=0, buffered=0, whilewhile=0, walkflush=0, warpflush=0, warppp=0)
ncand = npair = iters = bodyit = 0
for w0 in warps:
    lanes = launch[w0:w0 + 32]; R = [rows(i) for i in lanes]; nrow = len(R[0])
    for l, i in enumerate(lanes):
        nc_i = np_i = 0
        for rr in R[l]:
            if rr:
                nc_i += rr[1] - rr[0]; np_i += sum(hit(i, j) for j in range(*rr))
        ncand += nc_i; npair += np_i
        # warppp: this particle has the warp to itself
        tot['warppp'] += (ROW * math.ceil(nrow / 32) + a.scan + math.ceil(nc_i / 32) * (a.cand + a.map + a.queue)
                               + math.ceil(np_i / 32) * (a.body + a.qbody) + a.reduce + a.own)
    buf = [0] * 32
    for q in range(nrow):
        rr = [R[l][q] for l in range(32)]
        ln = [(x[1] - x[0]) if x else 0 for x in rr]
        tot['lockstep'] += ROW; tot['buffered'] += ROW; tot['whilewhile'] += ROW
        for t in range(max(ln)):
            iters += 1
            tot['lockstep'] += a.cand
            if any(t < ln[l] and hit(lanes[l], rr[l][0] + t) for l in range(32)):
                tot['lockstep'] += a.body; bodyit += 1
        # buffered: S = 2 slots, T = 16 holders, 4 + 6 instructions of bookkeeping
        j = [x[0] if x else 0 for x in rr]; e = [x[1] if x else 0 for x in rr]
        while any(j[l] < e[l] for l in range(32)):
            adv = [l for l in range(32) if j[l] < e[l] and buf[l] < 2]
            if adv:
                tot['buffered'] += a.cand + 4
                for l in adv:
                    buf[l] += hit(lanes[l], j[l]); j[l] += 1
            if sum(b > 0 for b in buf) >= 16 or not adv:
                tot['buffered'] += a.body + 6; buf = [max(b - 1, 0) for b in buf]
        # while-while: search to the next neighbour, then one body
        j = [x[0] if x else 0 for x in rr]
        while any(j[l] < e[l] for l in range(32)):
            steps, found = 0, [False] * 32
            for l in range(32):
                k = 0
                while j[l] < e[l]:
                    k += 1
                    if hit(lanes[l], j[l]): found[l] = True; break
                    j[l] += 1
                steps = max(steps, k)
            tot['whilewhile'] += steps * a.cand + (a.body + 4 if any(found) else 0)
            j = [j[l] + found[l] for l in range(32)]
    while any(buf):
        tot['buffered'] += a.body + 6; buf = [max(b - 1, 0) for b in buf]
    # walkflush, the per-lane flushes of the fourteenth session (one list; a row longer than the slots, which the lattice never has, is left out)
    cnt = [0] * 32
    for q in range(nrow):
        rr = [R[l][q] for l in range(32)]
        ln = [(x[1] - x[0]) if x else 0 for x in rr]
        full = [l for l in range(32) if cnt[l] + ln[l] > a.slots]
        if full:
            tot['walkflush'] += max(cnt[l] for l in full) * a.flush + 5
            for l in full: cnt[l] = 0
        tot['walkflush'] += ROW + 3 + max(ln) * a.walk
        for l in range(32):
            if rr[l]: cnt[l] += sum(hit(lanes[l], j) for j in range(*rr[l]))
    tot['walkflush'] += max(cnt) * a.flush + 5
    cnt = [0] * 32
    for q in range(nrow):
        rr = [R[l][q] for l in range(32)]
        ln = [(x[1] - x[0]) if x else 0 for x in rr]
        if any(cnt[l] + ln[l] > a.slots for l in range(32)):
            tot['warpflush'] += max(cnt) * a.flush + 5 + 4
            cnt = [0] * 32
        tot['warpflush'] += ROW + 3 + max(ln) * a.walk
        for l in range(32):
            if rr[l]: cnt[l] += sum(hit(lanes[l], j) for j in range(*rr[l]))
    tot['warpflush'] += max(cnt) * a.flush + 5
n = 32 * len(warps)
ideal = (ncand * a.cand + npair * a.body) / 32 / n + nrow * ROW / 32
print(f"{a.dim}-D, cells of 2h/{a.reach}" + (f" (2h/{RX} along x)" if RX != a.reach else "") + f": {ncand / n:.0f} candidates and {npair / n:.0f} neighbours a particle; "
      f"miss {a.cand}, body {a.body} instructions")
print(f"lockstep: body runs in {bodyit / iters:.2f} of the iterations, lane use in the body {npair / (32 * bodyit):.2f}")
for k, v in tot.items():
    print(f"  {k:10s} {v / n:7.0f} warp-instructions a particle ({v / n / ideal:.2f} x the ideal {ideal:.0f})")

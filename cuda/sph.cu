// sphyrna CUDA kernels: WCSPH of DualSPHysics v5.4 (numerics.md), single phase, DBC.
// Every pair term is a __device__ twin of the Rust function of the same name in src/physics;
// tests/gpu (scripts/gpu-check.sh) compares the twins on random pairs.
#include "sph_params.h"

#define PHYS __device__ __forceinline__
#define ALMOST_ZERO 1e-18f

// ---------------------------------------------------------------- square root and reciprocals
// The pair loops' square root, reciprocal and quotient. By default the special-function unit's
// approximations (sqrt(x) = x rsqrt(x), 1/x, a (1/b): within 2 ulp), what DualSPHysics's GPU
// kernels get from its build (-use_fast_math, src/source/Makefile, USE_FAST_MATH=YES): 1 to 2
// instructions each, 4.5 % faster on SPHERIC-2 at 4 M particles on an H100 (BENCHMARKS.md,
// "GPU throughput"), and the same bits from run to run. With -DSPHYRNA_IEEE_MATH (at build:
// SPHYRNA_IEEE_MATH=1, build.rs) they round correctly, bit for bit as sqrtf, 1/x and
// x/y (sqrt.rn, rcp.rn, div.rn), without nvcc's guard that sends denormal, infinite and
// extreme-exponent arguments to a slow subroutine: the pair terms never see such arguments
// (r^2 >= 1e-18, densities near rho0, r^2 + eta^2 >= eta^2), so 3 to 5 instructions instead
// of 10. Either way they agree with the CPU's IEEE operations to
// far better than the 1e-5 of the pair-twin check (pair_terms_check exercises pair_rcp, in
// artificial_viscosity_pi; the whole-run comparisons of gpu-check cover the rest).
#ifdef SPHYRNA_EMU  // the kernel emulator (cuda/emu): the same to float rounding
PHYS float approx_rsqrt(float x) { return emu_approx_rsqrt(x); }
PHYS float approx_rcp(float x) { return emu_approx_rcp(x); }
#else
PHYS float approx_rsqrt(float x) { float y; asm("rsqrt.approx.ftz.f32 %0, %1;" : "=f"(y) : "f"(x)); return y; }
PHYS float approx_rcp(float x) { float y; asm("rcp.approx.ftz.f32 %0, %1;" : "=f"(y) : "f"(x)); return y; }
#endif
#ifdef SPHYRNA_IEEE_MATH
/// sqrt(x), correctly rounded, for normal x.
PHYS float pair_sqrt(float x) {
    float y = approx_rsqrt(x);
    float s = x * y, hy = 0.5f * y;
    return fmaf(fmaf(-s, s, x), hy, s);
}
/// 1/x, correctly rounded, for normal x with a normal reciprocal.
PHYS float pair_rcp(float x) {
    float r = approx_rcp(x);
    return fmaf(r, -fmaf(x, r, -1.f), r);
}
/// a/b, correctly rounded, for normal b and a quotient far from overflow and underflow.
PHYS float pair_div(float a, float b) {
    float r = approx_rcp(b);
    r = fmaf(r, fmaf(-b, r, 1.f), r);
    float q = fmaf(a, r, 0.f);
    return fmaf(r, fmaf(-b, q, a), q);
}
#else
/// sqrt(x) within 2 ulp, for x > 0 (x = 0 gives NaN: the pair loops have r^2 >= 1e-18).
PHYS float pair_sqrt(float x) { return x * approx_rsqrt(x); }
/// 1/x within 1 ulp.
PHYS float pair_rcp(float x) { return approx_rcp(x); }
/// a/b within 2 ulp.
PHYS float pair_div(float a, float b) { return a * approx_rcp(b); }
#endif

// ---------------------------------------------------------------- pair terms (twins)
PHYS float wendland_w(float r, const KernelConsts& k) {
    float q = r / k.h;
    if (q >= 2.f) return 0.f;
    float w = 1.f - 0.5f * q, w2 = w * w;
    return k.alpha * w2 * w2 * (2.f * q + 1.f);
}
// F = c (2h - r)^3 with c = -5 alpha / h^2 (1/(2h))^3, as in the CPU twin, bit for bit:
// 2h - r is exact for r >= h (Sterbenz), where F is small, so F is within a few ulp there
// too; 4 instructions a pair (the 1 - r/(2h) forms take 5 and 6, and the fused one comes
// only within 8.8e-6 of the CPU's q = r (1/h) form near r = 2h).
PHYS float wendland_fac(float r, const KernelConsts& k) {
    const float inv2h = 0.5f / k.h, c = -5.f * k.alpha / (k.h * k.h) * (inv2h * inv2h * inv2h);
    const float t = 2.f * k.h - r;
    return c * (t * t * t);
}
PHYS float cubic_spline_w(float r, const KernelConsts& k) {
    float q = r / k.h;
    if (q <= 1.f) return k.alpha * (1.f - 1.5f * q * q + 0.75f * q * q * q);
    if (q <= 2.f) { float t = 2.f - q; return k.alpha * 0.25f * t * t * t; }
    return 0.f;
}
PHYS float cubic_spline_fac(float r, const KernelConsts& k) {
    float q = r * (1.f / k.h);
    float dwdr;
    if (q <= 1.f) dwdr = k.alpha / k.h * (-3.f * q + 2.25f * q * q);
    else { float t = 2.f - q; dwdr = -0.75f * k.alpha / k.h * t * t; }
    return dwdr / r;
}
PHYS float tensile_r(float p, float rho) { float c = p > 0.f ? 0.01f : -0.2f; return c * p / (rho * rho); }
PHYS float cubic_spline_tensile_correction(float w, float w_dp, float p_i, float rho_i, float p_j, float rho_j) {
    float f = w / w_dp, f2 = f * f;
    return f2 * f2 * (tensile_r(p_i, rho_i) + tensile_r(p_j, rho_j));
}
PHYS float tait_pressure(float rho, float rho0, float b, float gamma) {
    float x = rho * (1.f / rho0), xg;
    if (gamma == 7.f) { float x2 = x * x; xg = x2 * x2 * x2 * x; }
    else xg = powf(x, gamma);
    return b * (xg - 1.f);
}
// (-2 alpha c0 h) is a loop constant and vdotr / (r^2 + eta^2) the viscous-dt term, which the
// pair body has; the division by rho_i + rho_j is a reciprocal and a product (pair_rcp; with
// -DSPHYRNA_IEEE_MATH within 1.5 ulp of the CPU twin's quotient, 3 instructions a pair less
// than a correctly rounded quotient).
PHYS float artificial_viscosity_pi(float vdotr, float inv_r2eta2, float h, float c0, float alpha, float rho_i, float rho_j) {
    float pi = (-2.f * alpha * c0 * h) * (vdotr * inv_r2eta2) * pair_rcp(rho_i + rho_j);
    return vdotr < 0.f ? pi : 0.f;
}
PHYS float laminar_viscosity_factor(float mass_j, float nu0, float rdotgradw, float inv_r2eta2, float rho_i, float rho_j) {
    return mass_j * 4.f * nu0 * rdotgradw * inv_r2eta2 / (rho_i + rho_j);
}
struct HydroSeries { float k1, k2, k3; };
PHYS HydroSeries fourtakas_series(float rho0, float gz, float inv_gamma) {
    float a = inv_gamma;
    float c2 = 0.5f * a * (a - 1.f);
    float c3 = c2 * (a - 2.f) / 3.f;
    return {rho0 * a * gz, rho0 * c2 * (gz * gz), rho0 * c3 * (gz * gz * gz)};
}
PHYS float fourtakas_hydrostatic_density(float dz, const HydroSeries& k) { return dz * (k.k1 + dz * (k.k2 + dz * k.k3)); }
PHYS float density_diffusion(float ddt_kh_cs0, float vol_j, float rho_i, float rho_j, float rho_h, float r2fac, float inv_r2eta2) {
    return ddt_kh_cs0 * vol_j * ((rho_i - rho_j) + rho_h) * r2fac * inv_r2eta2;
}

// Twin of src/physics/force.rs: pressure force of fluid j on boundary b, F = s r_bj.
PHYS float boundary_pressure_force(float mass_b, float mass_j, float p_b, float p_j, float rho_b, float rho_j, float fac) {
    return -mass_b * mass_j * (p_b + p_j) / (rho_b * rho_j) * fac;
}

// Pair-term check: one thread per random pair, every term (see src/backend/cuda/check.rs).
extern "C" __global__ void pair_terms_check(const KernelConsts k, unsigned n, const float* in, float* out) {
    unsigned i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i >= n) return;
    const float* a = in + 8 * i;
    float* o = out + 11 * i;
    float r = a[0];
    o[0] = wendland_w(r, k);
    o[1] = wendland_fac(r, k);
    o[2] = cubic_spline_w(r, k);
    o[3] = cubic_spline_fac(r, k);
    o[4] = cubic_spline_tensile_correction(a[1], k.w_dp, a[2], a[3], a[4], a[5]);
    o[5] = tait_pressure(a[3], 1000.f, a[6], 7.f) + tait_pressure(a[5] * 0.001f, 1.f, a[6], 1.4f);
    o[6] = artificial_viscosity_pi(a[2] * 1e-4f, a[7], k.h, 40.f, 0.02f, a[3], a[5]);
    o[7] = laminar_viscosity_factor(0.1f, 1e-6f, a[1], a[7], a[3], a[5]);
    o[8] = fourtakas_hydrostatic_density(a[4] * 1e-7f, fourtakas_series(1000.f, 0.05f, 1.f / 7.f));
    o[9] = density_diffusion(0.2f, 1e-4f, a[3], a[5], a[6] * 1e-6f, a[1], a[7]);
    o[10] = boundary_pressure_force(0.1f, 0.09f, a[2], a[4], a[3], a[5], wendland_fac(r, k));
}

// ---------------------------------------------------------------- cells and positions
// The cells are those of the full grid over the domain (gn cells per axis, edge cell_size);
// the kernels see the window of them that holds the fluid (src/neighbour/window.rs): ncx x
// ncy x ncz cells from cell_off. Cell coordinates below are window coordinates.
__device__ __forceinline__ void global_cell(const SphParams& p, double x, double y, double z, int& gx, int& gy, int& gz) {
    gx = min(max((int)((x - p.map_min[0]) / p.cell_size_x), 0), p.gn[0] - 1);
    gy = min(max((int)((y - p.map_min[1]) / p.cell_size), 0), p.gn[1] - 1);
    gz = min(max((int)((z - p.map_min[2]) / p.cell_size), 0), p.gn[2] - 1);
}
// Window cell (cx, cy, cz) of full-grid cell (gx, gy, gz); a cell outside the window gets the
// nearest window cell (a particle's cell-relative position then reaches beyond its cell, which
// the pair loops allow). Returns whether the cell is inside the window.
__device__ __forceinline__ bool window_cell(const SphParams& p, int gx, int gy, int gz, int& cx, int& cy, int& cz) {
    cx = gx - p.cell_off[0]; cy = gy - p.cell_off[1]; cz = gz - p.cell_off[2];
    const bool inside = cx >= 0 && cx < p.ncx && cy >= 0 && cy < p.ncy && cz >= 0 && cz < p.ncz;
    cx = min(max(cx, 0), p.ncx - 1);
    cy = min(max(cy, 0), p.ncy - 1);
    cz = min(max(cz, 0), p.ncz - 1);
    return inside;
}
// The window cell of a point.
__device__ __forceinline__ void cell_of(const SphParams& p, double x, double y, double z, int& cx, int& cy, int& cz) {
    int gx, gy, gz;
    global_cell(p, x, y, z, gx, gy, gz);
    window_cell(p, gx, gy, gz, cx, cy, cz);
}

// Rank of full-grid cell (gx, gy, gz), outside the window, among the full grid's cells outside
// the window in the grid's order (x fastest): its linear index less the window cells before
// it. The boundary sort keys such a cell ncells + 1 + rank, so that each is a bucket of its
// own after the window's cells (keys up to the full grid's count). With a single bucket for
// all of them, ordered by id with one thread, SPHERIC-2 (whose fluid fills a corner of the
// tank) did not finish its first step in 80 s at 4 M particles on an H200.
__device__ __forceinline__ unsigned outside_rank(const SphParams& p, int gx, int gy, int gz) {
    const unsigned lin = (unsigned)gx + (unsigned)p.gn[0] * ((unsigned)gy + (unsigned)p.gn[1] * (unsigned)gz);
    const int x = gx - p.cell_off[0], y = gy - p.cell_off[1], z = gz - p.cell_off[2];
    unsigned before = (unsigned)min(max(z, 0), p.ncz) * (unsigned)(p.ncx * p.ncy);  // whole layers
    if (z >= 0 && z < p.ncz) {
        before += (unsigned)min(max(y, 0), p.ncy) * (unsigned)p.ncx;  // whole rows of its layer
        if (y >= 0 && y < p.ncy) before += (unsigned)min(max(x, 0), p.ncx);
    }
    return lin - before;
}

// The extent of a set of cells, b = min x, y, z, then max x, y, z (empty: min 0x7fffffff,
// max -1, the identity of both), over the block: on warp 0, lane a < 6 gets bound a in mine.
// Every thread of the block must call it; returns true on warp 0.
__device__ __forceinline__ bool block_box(int b[6], int& mine) {
    __shared__ int warp_box[6][32];
    const int big = 0x7fffffff;
    const unsigned lane = threadIdx.x & 31, w = threadIdx.x >> 5, nw = (blockDim.x + 31) >> 5;
    for (int a = 0; a < 3; a++) {
        b[a] = __reduce_min_sync(0xffffffffu, b[a]);
        b[3 + a] = __reduce_max_sync(0xffffffffu, b[3 + a]);
    }
    if (lane == 0)
        for (int a = 0; a < 6; a++) warp_box[a][w] = b[a];
    __syncthreads();
    if (w != 0) return false;
    for (int a = 0; a < 6; a++) b[a] = lane < nw ? warp_box[a][lane] : (a < 3 ? big : -1);
    for (int a = 0; a < 3; a++) {
        b[a] = __reduce_min_sync(0xffffffffu, b[a]);
        b[3 + a] = __reduce_max_sync(0xffffffffu, b[3 + a]);
    }
    mine = b[0];  // every lane holds all six; selects, not an indexed (local-memory) read
#pragma unroll
    for (int a = 1; a < 6; a++) mine = lane == (unsigned)a ? b[a] : mine;
    return true;
}

// The sort key of a particle at (x, y, z) that is not excluded, and its full-grid cell: its
// window cell's index; in the boundary sort (bound), a particle outside the window gets
// ncells + 1 + outside_rank of its cell (see cell_keys). cell_keys and the update kernels (which
// key the fluid as they move it) both call it, so that both give the same keys.
__device__ __forceinline__ unsigned sort_key(const SphParams& p, bool bound, double x, double y, double z, int& gx, int& gy,
                                             int& gz) {
    global_cell(p, x, y, z, gx, gy, gz);
    int cx, cy, cz;
    if (window_cell(p, gx, gy, gz, cx, cy, cz) || !bound) return cx + p.ncx * (cy + p.ncy * cz);
    return p.ncells + 1 + outside_rank(p, gx, gy, gz);
}

// The extent of the block's fluid particles in full-grid cells (fluid: the thread's particle is
// one, not excluded, in cell (gx, gy, gz)) to box + 6 blockIdx.x, when box is not null. Every
// thread of the block must call it.
__device__ __forceinline__ void store_block_box(bool fluid, int gx, int gy, int gz, int* box) {
    if (box == nullptr) return;  // uniform: a kernel argument
    // A plain store a block, no atomics: the fluid's extent as one box updated by atomics
    // (one L2 line, whose atomics the card serialises) cost about a quarter of the 2-D step
    // at one atomic per warp and bound on an H100, and about 3 % at one read of it a block
    // and an atomic where that changed it.
    const int big = 0x7fffffff;
    int b[6] = {fluid ? gx : big, fluid ? gy : big, fluid ? gz : big, fluid ? gx : -1, fluid ? gy : -1, fluid ? gz : -1};
    int mine;
    if (block_box(b, mine) && threadIdx.x < 6) box[6 * blockIdx.x + threadIdx.x] = mine;
}

// Sort keys of particles [first, np): the window cell index, or ncells for excluded particles;
// (bound != 0, the boundary sort) a boundary particle outside the window gets ncells + 1 +
// outside_rank of its cell, after the window's cells, and is then in no cell of the
// neighbour search: no fluid particle is within 2h of it (the window's margin). Counts per
// key by atomics into begin[key + 1] (the begin array, zeroed, serves as the counts: see
// scan_blocks and scatter; the order within a cell is fixed afterwards by id). box (may be
// null) receives the extent of the block's fluid particles in full-grid cells, 6 ints at
// box + 6 blockIdx.x (block_box; reduce_boxes takes the whole fluid's).
extern "C" __global__ void cell_keys(const SphParams p, unsigned first, int bound, const double* pos,
                                     const unsigned char* out, unsigned* key, unsigned* begin, int* box) {
    unsigned i = first + blockIdx.x * blockDim.x + threadIdx.x;
    const bool valid = i < p.np;
    bool fluid = false;
    int gx = 0, gy = 0, gz = 0;
    if (valid) {
        unsigned k = p.ncells;
        if (!out[i]) {
            k = sort_key(p, bound, pos[3 * i], pos[3 * i + 1], pos[3 * i + 2], gx, gy, gz);
            fluid = i >= p.npb;
        }
        key[i - first] = k;
        atomicAdd(&begin[k + 1], 1u);
    }
    store_block_box(fluid, gx, gy, gz, box);
}

// The fluid's extent over the n block boxes of cell_keys, into bbox[0..6] (min x, y, z, then
// max x, y, z; empty: 0x7fffffff and -1), and bbox[6] = *first_out (the first excluded
// particle, begin[ncells] of the fluid sort), so that one copy to the host brings both. One
// block; each thread has RB_UNROLL boxes in flight (the boxes are in L2; see reduce_partials).
#define RB_UNROLL 4
extern "C" __global__ void reduce_boxes(unsigned n, const int* box, const unsigned* first_out, int* bbox) {
    const int big = 0x7fffffff;
    int b[6] = {big, big, big, -1, -1, -1};
    for (unsigned i0 = threadIdx.x; i0 < n; i0 += RB_UNROLL * blockDim.x) {
        int v[RB_UNROLL][6];
#pragma unroll
        for (int k = 0; k < RB_UNROLL; k++) {
            const unsigned i = i0 + k * blockDim.x;
#pragma unroll
            for (int a = 0; a < 6; a++) v[k][a] = i < n ? box[6 * i + a] : (a < 3 ? big : -1);
        }
#pragma unroll
        for (int k = 0; k < RB_UNROLL; k++)
            for (int a = 0; a < 3; a++) { b[a] = min(b[a], v[k][a]); b[3 + a] = max(b[3 + a], v[k][3 + a]); }
    }
    int mine;
    if (block_box(b, mine) && threadIdx.x < 7) bbox[threadIdx.x] = threadIdx.x < 6 ? mine : (int)*first_out;
}

// Inclusive scan of v over a block of 1024 threads (warp shuffles, then one warp over the
// 32 warp totals); total = the block's sum.
__device__ __forceinline__ unsigned block_inclusive_scan(unsigned v, unsigned& total) {
    __shared__ unsigned warp_sum[32];
    const unsigned lane = threadIdx.x & 31, w = threadIdx.x >> 5;
    unsigned x = v;
    for (unsigned o = 1; o < 32; o <<= 1) {
        unsigned y = __shfl_up_sync(0xffffffffu, x, o);
        if (lane >= o) x += y;
    }
    if (lane == 31) warp_sum[w] = x;
    __syncthreads();
    if (w == 0) {
        unsigned s = warp_sum[lane];
        for (unsigned o = 1; o < 32; o <<= 1) {
            unsigned y = __shfl_up_sync(0xffffffffu, s, o);
            if (lane >= o) s += y;
        }
        warp_sum[lane] = s;
    }
    __syncthreads();
    x += w > 0 ? warp_sum[w - 1] : 0u;
    total = warp_sum[31];
    __syncthreads();  // warp_sum is reused by the next call
    return x;
}

// The counting sort keeps one array a cell, begin (nkeys + 1 entries): cell_keys counts key k
// into begin[k + 1]; the scan turns begin[1..=nkeys] into the exclusive prefix sums, so that
// begin[k + 1] = start of key k, and sets begin[0] = start of key 0; the scatter's atomics then
// advance begin[k + 1] past key k's particles, which leaves begin[k + 1] = start of key k + 1.
// After the scatter, key k holds [begin[k], begin[k + 1]), and no cursor array is needed.
//
// Exclusive scan, level 1: each block of 1024 scans its part of begin[1..=n] in place and
// writes its total.
extern "C" __global__ void scan_blocks(unsigned n, unsigned* begin, unsigned* block_sum) {
    unsigned t = threadIdx.x, i = blockIdx.x * 1024 + t;
    unsigned v = i < n ? begin[i + 1] : 0, total;
    unsigned x = block_inclusive_scan(v, total);  // synchronises the block: all reads are done
    if (i < n) begin[i + 1] = x - v;
    if (t == 0) block_sum[blockIdx.x] = total;
}
// Level 2: one block scans the block totals in chunks of 1024 (any number of blocks).
extern "C" __global__ void scan_sums(unsigned nblocks, unsigned* block_sum) {
    unsigned carry = 0;
    for (unsigned c0 = 0; c0 < nblocks; c0 += 1024) {
        unsigned i = c0 + threadIdx.x;
        unsigned v = i < nblocks ? block_sum[i] : 0, total;
        unsigned x = block_inclusive_scan(v, total);
        if (i < nblocks) block_sum[i] = carry + x - v;
        carry += total;
    }
}
// Level 3: add the block offsets and the absolute base: begin[k + 1] = start of key k, and
// begin[0] = base.
extern "C" __global__ void scan_add(unsigned n, unsigned base, const unsigned* block_sum, unsigned* begin) {
    unsigned i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i < n) begin[i + 1] += block_sum[i / 1024] + base;
    if (i == 0) begin[0] = base;
}

// Scatter: slot of particle i in the new order; perm[slot] = i. Advances begin[key + 1] from
// the start of key to the start of key + 1.
extern "C" __global__ void scatter(unsigned first, unsigned n, const unsigned* key, unsigned* begin, unsigned* perm) {
    unsigned t = blockIdx.x * blockDim.x + threadIdx.x;
    if (t >= n) return;
    unsigned slot = atomicAdd(&begin[key[t] + 1], 1u);
    perm[slot] = first + t;
}

// Deterministic order within each cell (the atomics above are not): each cell's range of
// perm sorted by particle id, one thread a cell.
//
// Up to N particles (cells of h hold about 2 in 2-D, at most 4 in the dam break at 4 M, and
// about 8 in 3-D at h = 2 dp): the cell's indices and ids are loaded
// into registers (independent loads, no chain), each particle's slot is its rank, the number
// of smaller ids in the cell (ids are unique), and the indices are written to their slots.
template <int N>
__device__ __forceinline__ void sort_cell_by_rank(unsigned b, unsigned n, const unsigned* idp, unsigned* perm) {
    unsigned v[N], id[N];
#pragma unroll
    for (int k = 0; k < N; k++) {
        v[k] = k < n ? perm[b + k] : 0u;
        id[k] = k < n ? idp[v[k]] : 0xffffffffu;
    }
#pragma unroll
    for (int k = 0; k < N; k++) {
        unsigned r = 0;
#pragma unroll
        for (int m = 0; m < N; m++) r += id[m] < id[k];
        if (k < n) perm[b + r] = v[k];
    }
}
// Larger buckets (cells of 2h/3 or coarser, a step's excluded particles): insertion sort in
// place, with one thread; no bucket holds many (see outside_rank).
__device__ void sort_cell_by_insertion(unsigned b, unsigned e, const unsigned* idp, unsigned* perm) {
    for (unsigned i = b + 1; i < e; i++) {
        unsigned v = perm[i], id = idp[v];
        unsigned j = i;
        while (j > b && idp[perm[j - 1]] > id) { perm[j] = perm[j - 1]; j--; }
        perm[j] = v;
    }
}
extern "C" __global__ void sort_cells_by_id(unsigned nkeys, const unsigned* begin, const unsigned* idp, unsigned* perm) {
    unsigned c = blockIdx.x * blockDim.x + threadIdx.x;
    if (c >= nkeys) return;
    const unsigned b = begin[c], n = begin[c + 1] - b;
    if (n < 2) return;
    if (n <= 8) sort_cell_by_rank<8>(b, n, idp, perm);
    else if (n <= 16) sort_cell_by_rank<16>(b, n, idp, perm);
    else sort_cell_by_insertion(b, b + n, idp, perm);
}

// Gathers: dst[i] = src[perm[i]] for i in [first, first + n).
extern "C" __global__ void gather_f4(unsigned first, unsigned n, const unsigned* perm, const float4* src, float4* dst) {
    unsigned i = first + blockIdx.x * blockDim.x + threadIdx.x;
    if (i < first + n) dst[i] = src[perm[i]];
}
extern "C" __global__ void gather_u8(unsigned first, unsigned n, const unsigned* perm, const unsigned char* src, unsigned char* dst) {
    unsigned i = first + blockIdx.x * blockDim.x + threadIdx.x;
    if (i < first + n) dst[i] = src[perm[i]];
}
// Ids and exclusion flags in one pass.
extern "C" __global__ void gather_id_out(unsigned first, unsigned n, const unsigned* perm, const unsigned* idp,
                                         unsigned* idp_dst, const unsigned char* out, unsigned char* out_dst) {
    unsigned i = first + blockIdx.x * blockDim.x + threadIdx.x;
    if (i < first + n) {
        unsigned j = perm[i];
        idp_dst[i] = idp[j];
        out_dst[i] = out[j];
    }
}
// Cell-relative float positions (numerics.md B3): xyz relative to the particle's cell corner,
// differences taken in double; w carries the packed cell coordinates.
// (x, y, z) relative to the corner of window cell (cx, cy, cz), whose packed code is `code`.
__device__ __forceinline__ float4 relative_to_cell(const SphParams& p, double x, double y, double z, int cx, int cy, int cz,
                                                   unsigned code) {
    // The corner from the full-grid cell index: the same double as without a window.
    const int gx = cx + p.cell_off[0], gy = cy + p.cell_off[1], gz = cz + p.cell_off[2];
    return make_float4((float)(x - (p.map_min[0] + gx * p.cell_size_x)), (float)(y - (p.map_min[1] + gy * p.cell_size)),
                       (float)(z - (p.map_min[2] + gz * p.cell_size)), __uint_as_float(code));
}
__device__ __forceinline__ float4 cell_position(const SphParams& p, double x, double y, double z) {
    int cx, cy, cz;
    cell_of(p, x, y, z, cx, cy, cz);
    unsigned code = (unsigned)cx | ((unsigned)cy << p.bits_x) | ((unsigned)cz << (p.bits_x + p.bits_y));
    return relative_to_cell(p, x, y, z, cx, cy, cz, code);
}
// The position gather, one pass: pos_dst[i] = pos[perm[i]] and posc[i] its cell-relative
// position. pos_dst is the acceleration buffer (24 bytes a particle, dead between the update
// and the next interaction), which then swaps roles with pos (device.rs gather_all).
extern "C" __global__ void gather_pos_cell(const SphParams p, const unsigned* perm, const double* pos, double* pos_dst,
                                           float4* posc) {
    unsigned i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i >= p.np) return;
    unsigned j = perm[i];
    double x = pos[3 * j], y = pos[3 * j + 1], z = pos[3 * j + 2];
    pos_dst[3 * i] = x; pos_dst[3 * i + 1] = y; pos_dst[3 * i + 2] = z;
    posc[i] = cell_position(p, x, y, z);
}
// perm = 0, 1, ..., n - 1.
extern "C" __global__ void fill_identity(unsigned n, unsigned* perm) {
    unsigned i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i < n) perm[i] = i;
}

__device__ __forceinline__ void unpack_cell(const SphParams& p, float w, int& cx, int& cy, int& cz) {
    unsigned c = __float_as_uint(w);
    cx = c & ((1u << p.bits_x) - 1u);
    cy = (c >> p.bits_x) & ((1u << p.bits_y) - 1u);
    cz = c >> (p.bits_x + p.bits_y);
}

// ---------------------------------------------------------------- interaction
enum { K_CUBIC = 1, K_WENDLAND = 2 };
enum { V_ARTIFICIAL = 1, V_LAMINAR = 3 };
enum { DDT_NONE = 0, DDT_MOLTENI = 1, DDT_FOURTAKAS = 2, DDT_FOURTAKAS_FULL = 3 };

template <int KERNEL> PHYS float kfac(float r, const KernelConsts& k) {
    return KERNEL == K_WENDLAND ? wendland_fac(r, k) : cubic_spline_fac(r, k);
}
template <int KERNEL> PHYS float kw(float r, const KernelConsts& k) {
    return KERNEL == K_WENDLAND ? wendland_w(r, k) : cubic_spline_w(r, k);
}

// Loops over the rows of cells around (cx, cy, cz) of one cell list, reach cells each way, one
// more while the fluid's cell lists are kept from an earlier pass (p.skin > 0: a particle then
// lies up to p.skin, under half a cell, outside the cell it is listed in; device/kept.rs):
// row(b, e) for each row's range [b, e) of particles.
template <typename Row>
__device__ __forceinline__ void for_row_ranges(const SphParams& p, const unsigned* begin, int cx, int cy, int cz, Row row_fn) {
    const int kept = p.skin > 0.f, r = p.reach + kept, rx = p.reach_x + kept;
    int x0 = max(cx - rx, 0), x1 = min(cx + rx, p.ncx - 1);
    int y0 = max(cy - r, 0), y1 = min(cy + r, p.ncy - 1);
    int z0 = max(cz - r, 0), z1 = min(cz + r, p.ncz - 1);
    for (int z = z0; z <= z1; z++)
        for (int y = y0; y <= y1; y++) {
            unsigned row = p.ncx * (y + p.ncy * z);
            row_fn(begin[row + x0], begin[row + x1 + 1]);
        }
}
// f(j) for each candidate of those rows.
template <typename F>
__device__ __forceinline__ void for_rows(const SphParams& p, const unsigned* begin, int cx, int cy, int cz, F f) {
    for_row_ranges(p, begin, cx, cy, cz, [&](unsigned b, unsigned e) {
        for (unsigned j = b; j < e; j++) f(j);
    });
}

// near[c] = whether any row of boundary cells that a fluid particle of window cell c walks
// (for_row_ranges: reach cells each way, before the 3-D clip) holds a boundary particle; one thread
// a window cell, after each boundary sort. A fluid particle of a cell with near[c] = 0 has no
// boundary candidate, so fluid_forces skips its boundary walk (the row loop's begin loads and
// clip) with the same result. Cells flagged 0 are all but those within reach + 1 cells of a
// wall: at the start, about 99 % of the fluid's cells in the 2-D dam break at 4 M particles
// and about 80 % in SPHERIC-2 (estimates from the fluid's extent in cells).
extern "C" __global__ void mark_near_boundary(const SphParams p, const unsigned* begin_b, unsigned char* near) {
    const unsigned c = blockIdx.x * blockDim.x + threadIdx.x;
    if (c >= p.ncells) return;
    const int cx = c % p.ncx, cy = (c / p.ncx) % p.ncy, cz = c / (p.ncx * p.ncy);
    bool any = false;
    for_row_ranges(p, begin_b, cx, cy, cz, [&](unsigned b, unsigned e) { any |= b != e; });
    near[c] = any;
}

// Distance along one axis from a particle at c (relative to its cell's corner) to the cell
// slab a cells away (a < 0: below), cells of edge L; 0 inside the slab.
__device__ __forceinline__ float slab_gap(float c, int a, float L) {
    return fmaxf(0.f, fmaxf((float)a * L - c, c - (float)(a + 1) * L));
}

// The cells' edge and reach along x, the rows' axis: their own (AX, cells finer along x, the
// 3-D single-phase grid of device/cells.rs) or those across (cells of one edge: one edge for the compiler to hold
// in the pair loop, two instructions a candidate fewer in 3-D). The AX edge is the float
// parameter edge_x, which the loop reads as an operand where the compiler does not hold it
// (cell_size_x, a double, was converted in every iteration: 24 instructions a 3-D miss
// against 22 with one edge).
template <bool AX> __device__ __forceinline__ float edge_x(const SphParams& p) {
    return AX ? p.edge_x : (float)p.cell_size;
}
template <bool AX> __device__ __forceinline__ int reach_x(const SphParams& p) { return AX ? p.reach_x : p.reach; }

// The candidate rows of the particle at pi (cell-relative position, cell (cx, cy, cz)) in one
// cell list: row(b, e, qy, qz) for each row of cells (fixed y, z) that can hold a neighbour,
// [b, e) its contiguous range of particles and (qy, qz) = p_i + (c_i - c_row) L its y and z
// offsets (loop constants of the row). This is the row-range traversal of numerics.md B3. In
// 3-D the rows are clipped to the support: a row is skipped when its slab lies beyond 2h, and
// its x range is cut to the cells within sqrt((2h)^2 - gap^2), a third fewer candidates at
// reach 2. The clip radius carries a margin of 1e-4 in r^2 (far above float rounding), so it
// drops only candidates that the r^2 test rejects. In 2-D the clip saves 14 to 20 % of the
// candidates and costs more than that per row: measured slower at cells of h, 2h/3 and 2h/4
// (BENCHMARKS.md, "GPU throughput"), so 2-D keeps the full rows.
//
// Cell lists kept from an earlier pass (p.skin = D > 0, device/kept.rs): every particle, target or
// candidate, lies within D (under half a cell) of the cell it is listed in, and pi is the
// target's position relative to its listed cell. A neighbour within 2h then lies in a listed
// cell within 2h + D of pi: one row more on a side where pi is within D of the cell's face
// (pi.z < D, or pi.z + D >= L), and in 3-D the clip radius 2h + D.
template <bool D3, bool AX, typename Row>
__device__ __forceinline__ void for_candidate_rows(const SphParams& p, const unsigned* __restrict__ begin, const float4& pi,
                                                   int cx, int cy, int cz, Row row_fn) {
    const int r = p.reach, rx = reach_x<AX>(p);
    const float L = (float)p.cell_size, Lx = edge_x<AX>(p), inv_lx = 1.f / Lx, D = p.skin;
    const float R = 2.f * p.h + D;
    const float clip2 = (D > 0.f ? R * R : p.fourh2) * 1.0001f;
    const int x0 = max(cx - rx - (pi.x < D), 0), x1 = min(cx + rx + (pi.x + D >= Lx), p.ncx - 1);
    const int y0 = D3 ? max(cy - r - (pi.y < D), 0) : 0, y1 = D3 ? min(cy + r + (pi.y + D >= L), p.ncy - 1) : 0;
    const int z0 = max(cz - r - (pi.z < D), 0), z1 = min(cz + r + (pi.z + D >= L), p.ncz - 1);
    for (int z = z0; z <= z1; z++) {
        const float gz = D3 ? slab_gap(pi.z, z - cz, L) : 0.f;
        for (int y = y0; y <= y1; y++) {
            int xa = x0, xb = x1;
            if (D3) {
                const float gy = slab_gap(pi.y, y - cy, L);
                const float g2 = gz * gz + gy * gy;
                if (g2 > clip2) continue;
                const float ext = sqrtf(clip2 - g2);
                xa = max(x0, cx + (int)floorf((pi.x - ext) * inv_lx));
                xb = min(x1, cx + (int)floorf((pi.x + ext) * inv_lx));
                // A boundary particle outside the cell window sits in the window's edge cell
                // but far from it: its clipped range can end before it starts, and
                // begin[row + xb + 1] would then lie before the array (row 0).
                if (xb < xa) continue;
            }
            const unsigned row = p.ncx * (y + p.ncy * z);
            row_fn(begin[row + xa], begin[row + xb + 1], pi.y + (float)(cy - y) * L, pi.z + (float)(cz - z) * L);
        }
    }
}

// r_ij = (dx, dy, dz) = (p_i - p_j) + (c_i - c_j) L in float (numerics.md B3) and r^2, for a
// candidate pj of the row with offsets (qy, qz); cxm = 2^23 + c_i,x; along x the cells' edge
// is edge_x<AX>.
struct PairGeometry { float dx, dy, dz, r2; };
// (a & b) | c in one instruction: ptxas makes two of the C form (a LOP3 that it does not merge
// with the OR of an immediate), one more a candidate of the pair loops.
#ifdef SPHYRNA_EMU
__device__ __forceinline__ unsigned and_or(unsigned a, unsigned b, unsigned c) { return (a & b) | c; }
#else
__device__ __forceinline__ unsigned and_or(unsigned a, unsigned b, unsigned c) {
    unsigned d;
    asm("lop3.b32 %0, %1, %2, %3, 0xEA;" : "=r"(d) : "r"(a), "r"(b), "r"(c));
    return d;
}
#endif
template <bool D3, bool AX>
__device__ __forceinline__ PairGeometry pair_geometry(const SphParams& p, const float4& pi, const float4& pj, float cxm,
                                                      float qy, float qz) {
    const float Lx = edge_x<AX>(p);
    // 2^23 + c_j,x as a float, exactly (one bit operation): c_i,x - c_j,x = cxm - jxm.
    const float jxm = __uint_as_float(and_or(__float_as_uint(pj.w), (1u << p.bits_x) - 1u, 0x4b000000u));
    const float dx = (pi.x - pj.x) + (cxm - jxm) * Lx;
    const float dy = D3 ? qy - pj.y : 0.f;
    const float dz = qz - pj.z;
    return {dx, dy, dz, dx * dx + dy * dy + dz * dz};
}
// Whether r^2 makes a pair: ALMOST_ZERO <= r^2 <= (2h)^2 (the lower bound drops the particle
// itself and exact overlaps).
__device__ __forceinline__ bool in_support(const SphParams& p, float r2) { return !(r2 > p.fourh2 || r2 < ALMOST_ZERO); }

// f(j, dx, dy, dz, r2, with + j...) for every neighbour j in the candidates [b, e) of one row
// (offsets qy, qz; cxm = 2^23 + c_i,x): `with` are arrays indexed as posc (none, or the
// neighbours' velocities and pressure terms of fluid_forces). The load of candidate j + 1 is
// issued before candidate j is tested, so that its latency overlaps j's test and pair body:
// the fluid kernel waits on L1 for 41 % of its cycles without it, and runs 2.8 % faster in
// SPHERIC-2 with it (BENCHMARKS.md, "GPU throughput"). The load is not clamped to the row:
// the position arrays hold one element past the particles (device/mod.rs, POS_PAD), so the
// last candidate's load of posc[e] is in bounds, two instructions a candidate fewer.
// ptxas unrolls neither loop by itself. In 2-D (and on 3-D grids of one edge, which the
// two-phase kernels use) the loop is unrolled by 2 and indexes posc by j. On the 3-D grid
// finer along x (AX), SPHERIC-2's default, it walks a pointer and is unrolled by PAIR_UNROLL_3D
// (4): the unrolled loads then share one address, at offsets of 16 bytes; the `with` pointers
// are walked along with it (with + j would cost each pair body a constant load of the array's
// address and a 64-bit multiply-add per array). SPHERIC-2's fluid walk (scripts/sass-count.sh)
// has a miss path of 18.75 instructions and a hit path of 60.75: 16.75 and 63.5 with its two
// arrays indexed by j, 22 and 70 with the clamped load, 20.5 and 69.5 with the index unrolled
// by 2 (FORCES_MIN_BLOCKS_3D below). In 2-D the pointer walk and the unroll by 4 were
// slower.
#define PAIR_UNROLL_3D 4
template <bool D3, bool AX, typename F, typename... T>
__device__ __forceinline__ void for_row_neighbours(const SphParams& p, const float4* __restrict__ posc, const float4& pi,
                                                   float cxm, unsigned b, unsigned e, float qy, float qz, F f,
                                                   const T* __restrict__... with) {
    constexpr bool walk = D3 && AX;  // the pointer walk
    constexpr int unroll = walk ? PAIR_UNROLL_3D : 2;
    if (b >= e) return;
    float4 next = __ldg(posc + b);
    const float4* q = posc + b;
    if constexpr (walk) ((with += b), ...);
#pragma unroll(unroll)
    for (unsigned j = b; j < e; j++, q++) {
        const float4 pj = next;
        // Unconditional (no copy of next to keep); j + 1 <= e <= np.
        next = __ldg(walk ? q + 1 : posc + j + 1);
        const PairGeometry g = pair_geometry<D3, AX>(p, pi, pj, cxm, qy, qz);
        if constexpr (walk) {
            if (in_support(p, g.r2)) f(j, g.dx, g.dy, g.dz, g.r2, with...);
            ((with++), ...);
        } else {
            if (in_support(p, g.r2)) f(j, g.dx, g.dy, g.dz, g.r2, (with + j)...);
        }
    }
}

// Neighbours of the particle at pi in one cell list: f(j, dx, dy, dz, r2, with + j...) for
// every j with ALMOST_ZERO <= r2 <= (2h)^2, in the order of for_candidate_rows. A warp runs
// its lanes' rows in lock step and the pair body whenever one lane has a neighbour.
template <bool D3, bool AX, typename F, typename... T>
__device__ __forceinline__ void for_neighbours(const SphParams& p, const unsigned* __restrict__ begin,
                                               const float4* __restrict__ posc, const float4& pi, int cx, int cy, int cz,
                                               F f, const T* __restrict__... with) {
    const float cxm = 8388608.f + (float)cx;
    for_candidate_rows<D3, AX>(p, begin, pi, cx, cy, cz, [&](unsigned b, unsigned e, float qy, float qz) {
        for_row_neighbours<D3, AX>(p, posc, pi, cxm, b, e, qy, qz, f, with...);
    });
}

// Threads of a force-kernel block (BS_FORCES in device/mod.rs).
#define FORCES_BLOCK 128

#include "shifting.cuh"

// ---------------------------------------------------------------- dt terms of a particle
// What the time step needs of each particle (numerics.md A10): |a|^2 and |v|^2 (fluid), and
// the largest viscous-dt term v.r / (r^2 + eta^2) of its pairs.
struct DtTerms { float a, v, c; };
// x^2 + y^2 + z^2 with the roundings nvcc chose for it in reduce_dt before the fusion.
PHYS float norm2(float x, float y, float z) { return fmaf(z, z, fmaf(x, x, y * y)); }
// max that keeps NaN (fmaxf drops it): a non-finite acceleration makes dt non-finite and the
// run stops with a diagnosis instead of losing particles silently.
PHYS float nan_max(float a, float b) { return (a > b || a != a) ? a : b; }
__device__ __forceinline__ DtTerms dt_terms(float ax, float ay, float az, float4 v, float visc) {
    return {norm2(ax, ay, az), fmaxf(0.f, norm2(v.x, v.y, v.z)), fmaxf(0.f, visc)};
}
__device__ __forceinline__ float warp_max(float v) {
    for (int o = 16; o > 0; o >>= 1) v = nan_max(v, __shfl_down_sync(0xffffffffu, v, o));
    return v;
}
// The maxima of t over the block into out[0..3]; every thread of the block must call it.
__device__ __forceinline__ void block_max3(DtTerms t, float* out) {
    __shared__ float s[3][32];
    t.a = warp_max(t.a); t.v = warp_max(t.v); t.c = warp_max(t.c);
    const unsigned lane = threadIdx.x & 31, wid = threadIdx.x >> 5;
    if (lane == 0) { s[0][wid] = t.a; s[1][wid] = t.v; s[2][wid] = t.c; }
    __syncthreads();
    if (wid == 0) {
        const unsigned nw = blockDim.x >> 5;
        t.a = lane < nw ? s[0][lane] : 0.f; t.v = lane < nw ? s[1][lane] : 0.f; t.c = lane < nw ? s[2][lane] : 0.f;
        t.a = warp_max(t.a); t.v = warp_max(t.v); t.c = warp_max(t.c);
        if (lane == 0) { out[0] = t.a; out[1] = t.v; out[2] = t.c; }
    }
}

// ---------------------------------------------------------------- per-particle pressure terms
// terms[i] = (p_i, 1/rho_i) of every particle (Tait EOS, numerics.md A5; 1/rho correctly
// rounded), once a force pass: the fluid kernels read them with one 8-byte load a neighbour
// instead of evaluating the EOS and a reciprocal for each pair (10 instructions of the pair
// body for a load and its address: 4 to 6 fewer a pair).
// The same functions as in the pair body before, so the same bits. Boundary particles use the fluid's EOS constants, as the pair body does.
extern "C" __global__ void pressure_terms(const SphParams p, const float4* velrho, float2* terms) {
    const unsigned i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i >= p.np) return;
    const float rho = velrho[i].w;
    terms[i] = make_float2(tait_pressure(rho, p.rho0, p.b, p.gamma), pair_rcp(rho));
}

// Fluid particle i: continuity, pressure (Colagrossi-Landrini form), viscosity, density
// diffusion (numerics.md A4, A6, A7); gather only, no atomics. Writes (a, drho/dt) and
// returns the particle's dt terms (its largest viscous-dt term among them). near_b: the
// cells with boundary candidates (mark_near_boundary). pterms: the
// neighbours' (p_j, 1/rho_j) of pressure_terms. AX: cells finer along x (edge_x, reach_x).
// SLIP (mDBC2, SlipMode 2 and 3): wall[j] = (tangential velocity, on) of boundary particle j
// (mdbc.cuh): its viscous terms see v_i less that velocity, and one switched off (on = 0) has
// no mass; without SLIP, wall is not read. SHIFT: the particle's shifting sums (shifting.cuh
// shifting_pair, over the same pairs and volumes) into shift[i], its .w NaN where a boundary
// neighbour stops it (shift_mode 1: any, 2: a fixed one, id below fixed_ids), and into
// *shift_rate a bound on its shift per second of dt (shifting.cuh shifting_rate_bound), which
// the kept cell lists' skin pays; without SHIFT they are not summed.
template <int KERNEL, int VISCO, int DDT, bool D3, bool AX, bool SLIP, bool SHIFT>
__device__ __forceinline__ DtTerms fluid_forces(const SphParams& p, unsigned i, const float4* __restrict__ posc,
                                                const float4* __restrict__ velrho, const unsigned* __restrict__ begin_b,
                                                const unsigned* __restrict__ begin_f,
                                                const unsigned char* __restrict__ near_b, const float2* __restrict__ pterms,
                                                float4* __restrict__ acear, const float4* __restrict__ wall,
                                                float4* __restrict__ shift, const unsigned* __restrict__ idp, int shift_mode,
                                                unsigned fixed_ids, const ShiftRate& rate, float* shift_rate) {
    const float4 pi = posc[i], vi = velrho[i];
    int cx, cy, cz;
    unpack_cell(p, pi.w, cx, cy, cz);
    const float press_i = tait_pressure(vi.w, p.rho0, p.b, p.gamma);
    const float inv_rho_i = 1.f / vi.w;
    float ax = 0.f, ay = 0.f, az = 0.f, cont = 0.f, diff = 0.f, visc = 0.f;
    const HydroSeries hydro = fourtakas_series(p.rho0, p.ddt_gz, p.inv_gamma);
    bool near_bound = false;
    float4 sh = make_float4(0.f, 0.f, 0.f, 0.f);
    bool stopped = false;
    auto pair = [&](unsigned j, const float4* v_j, const float2* terms_j, bool bound, float dx, float dy, float dz,
                    float r2) {
        if (bound) near_bound = true;
        const float4 vj = __ldg(v_j);
        const float2 tj = __ldg(terms_j);
        float r = pair_sqrt(r2);
        float fac = kfac<KERNEL>(r, p.kernel);
        float dvx = vi.x - vj.x, dvy = vi.y - vj.y, dvz = vi.z - vj.z;
        float vdotr = dvx * dx + (D3 ? dvy * dy : 0.f) + dvz * dz;
        float inv_r2eta2 = pair_rcp(r2 + p.eta2);
        // Fluid neighbours all have the mass mass_fluid: their sums are taken with mass 1 and
        // scaled once per particle (two multiplications a pair less).
        float mass_j = bound ? p.mass_bound : 1.f;
        // The viscous terms' velocity difference (mDBC2's walls: the tangential one).
        float tvx = dvx, tvy = dvy, tvz = dvz, vdotr_t = vdotr;
        if (SLIP && bound) {
            const float4 w = __ldg(wall + j);
            tvx = vi.x - w.x; tvy = vi.y - w.y; tvz = vi.z - w.z;
            vdotr_t = tvx * dx + (D3 ? tvy * dy : 0.f) + tvz * dz;
            mass_j = mass_j * w.w;
        }
        float vcoef = bound ? p.visco_bound : p.visco;
        float inv_rho_j = tj.y;
        float vol_j = mass_j * inv_rho_j;
        cont += vol_j * fac * vdotr;
        if (SHIFT) {
            if (bound) stopped |= shift_mode == 1 || (shift_mode == 2 && idp[j] < fixed_ids);
            shifting_pair(sh, vol_j, dx, D3 ? dy : 0.f, dz, fac * dx, D3 ? fac * dy : 0.f, fac * dz);
        }
        float press_j = tj.x;
        float pfac = (press_i + press_j) * inv_rho_i * inv_rho_j;
        if (KERNEL == K_CUBIC)
            pfac += cubic_spline_tensile_correction(kw<KERNEL>(r, p.kernel), p.kernel.w_dp, press_i, vi.w, press_j, vj.w);
        if (VISCO == V_ARTIFICIAL) {
            pfac += artificial_viscosity_pi(vdotr_t, inv_r2eta2, p.h, p.cs0, vcoef, vi.w, vj.w);
        } else {
            float s = laminar_viscosity_factor(mass_j, vcoef, fac * r2, inv_r2eta2, vi.w, vj.w);
            ax += s * tvx; ay += s * tvy; az += s * tvz;
        }
        float sp = mass_j * pfac * fac;
        ax -= sp * dx;
        if (D3) ay -= sp * dy;
        az -= sp * dz;
        visc = fmaxf(visc, vdotr_t * inv_r2eta2);
        // Fluid pairs only. Molteni and Fourtakas drop the diffusion of a particle near a
        // boundary: near_bound is settled by the boundary walk before the fluid walk, and the
        // sum is then not used (below), so it is not tested a pair (2 instructions a pair).
        if (DDT != DDT_NONE && !bound) {
            float rho_h = DDT == DDT_MOLTENI ? 0.f : fourtakas_hydrostatic_density(dz, hydro);
            diff += density_diffusion(1.f, vol_j, vi.w, vj.w, rho_h, fac * r2, inv_r2eta2);  // x ddt_kh_cs0 below
        }
    };
    // The neighbours' velocity and pressure terms: in the Wendland, artificial-viscosity
    // kernels their pointers are walked with the candidate's (for_row_neighbours; on the 3-D
    // grid finer along x, 4.75 instructions fewer a pair body, 2 more a candidate, and
    // SPHERIC-2 at 4 M particles 1.8 % faster on an H100, BENCHMARKS.md, "GPU throughput");
    // the other kernels index them by j (the two pointers there cost 52 bytes more of spill in
    // the cubic, laminar 3-D kernel, untimed).
    auto pairs_in = [&](const unsigned* __restrict__ begin, bool bound) {
        if constexpr (KERNEL == K_WENDLAND && VISCO == V_ARTIFICIAL)
            for_neighbours<D3, AX>(
                p, begin, posc, pi, cx, cy, cz,
                [&](unsigned j, float dx, float dy, float dz, float r2, const float4* v_j, const float2* terms_j) {
                    pair(j, v_j, terms_j, bound, dx, dy, dz, r2);
                },
                velrho, pterms);
        else
            for_neighbours<D3, AX>(p, begin, posc, pi, cx, cy, cz, [&](unsigned j, float dx, float dy, float dz, float r2) {
                pair(j, velrho + j, pterms + j, bound, dx, dy, dz, r2);
            });
    };
    if (near_b[cx + p.ncx * (cy + p.ncy * cz)]) pairs_in(begin_b, true);  // else no boundary candidate (mark_near_boundary)
    // The boundary sums carry their mass; the fluid sums below are taken with mass 1.
    const float inv_mf = 1.f / p.mass_fluid;
    ax *= inv_mf; ay *= inv_mf; az *= inv_mf; cont *= inv_mf;
    if (SHIFT) { sh.x *= inv_mf; sh.y *= inv_mf; sh.z *= inv_mf; sh.w *= inv_mf; }
    pairs_in(begin_f, false);
    const float mf = p.mass_fluid;
    ax *= mf; ay *= mf; az *= mf; cont *= mf;
    if (SHIFT) {
        const float4 g = make_float4(sh.x * mf, sh.y * mf, sh.z * mf, stopped ? __uint_as_float(0x7fc00000u) : sh.w * mf);
        shift[i] = g;
        *shift_rate = stopped ? 0.f : shifting_rate_bound(g, vi.x, vi.y, vi.z, rate);
    }
    float drho = vi.w * cont;
    if (DDT != DDT_NONE && !((DDT == DDT_MOLTENI || DDT == DDT_FOURTAKAS) && near_bound)) drho += diff * (mf * p.ddt_kh_cs0);
    if (!D3) ay = 0.f;
    acear[i] = make_float4(ax, ay, az, drho);
    return dt_terms(ax, ay, az, vi, visc);
}
// DBC boundary particle i: continuity from fluid neighbours (numerics.md A4, A11.1);
// mass_of(j) is the neighbour's mass (one fluid mass, or per phase in multiphase.cuh).
template <int KERNEL, bool D3, bool AX, typename Mass>
__device__ __forceinline__ float bound_continuity_with(const SphParams& p, const float4* __restrict__ posc,
                                                      const float4* __restrict__ velrho, const unsigned* __restrict__ begin_f,
                                                      float4* __restrict__ acear, unsigned i, Mass mass_of) {
    const float4 pi = posc[i], vi = velrho[i];
    int cx, cy, cz;
    unpack_cell(p, pi.w, cx, cy, cz);
    float sum = 0.f, visc = 0.f;
    for_neighbours<D3, AX>(p, begin_f, posc, pi, cx, cy, cz, [&](unsigned j, float dx, float dy, float dz, float r2) {
        const float4 vj = velrho[j];
        float fac = kfac<KERNEL>(pair_sqrt(r2), p.kernel);
        float vdotr = (vi.x - vj.x) * dx + (D3 ? (vi.y - vj.y) * dy : 0.f) + (vi.z - vj.z) * dz;
        sum += pair_div(mass_of(j), vj.w) * fac * vdotr;
        visc = fmaxf(visc, pair_div(vdotr, r2 + p.eta2));
    });
    acear[i] = make_float4(0.f, 0.f, 0.f, vi.w * sum);
    return visc;
}
template <int KERNEL, bool D3, bool AX>
__device__ float bound_continuity(const SphParams& p, unsigned i, const float4* __restrict__ posc,
                                  const float4* __restrict__ velrho, const unsigned* __restrict__ begin_f,
                                  float4* __restrict__ acear) {
    return bound_continuity_with<KERNEL, D3, AX>(p, posc, velrho, begin_f, acear, i, [&](unsigned) { return p.mass_fluid; });
}

// Force kernels: blocks of FORCES_BLOCK, at least MINB of them resident per SM, which caps the
// registers at 65536 / (128 MINB) and sets how many warps an SM holds to hide the latency of
// the candidate loads: 8 blocks, 64 registers and 32 warps; 10 blocks, 48 registers and 40
// warps (timed on SPHERIC-2 and the 2-D dam break at 4 M particles, BENCHMARKS.md, "GPU
// throughput").
// - 2-D, 10 blocks (FORCES_MIN_BLOCKS_2D): the 2-D dam break's kernel needs no spill there
//   (laminar and cubic 2-D variants 4 to 20 bytes); 1.3 to 1.7 % faster than 8.
// - 3-D, 8 blocks (FORCES_MIN_BLOCKS_3D): SPHERIC-2's kernel (Wendland, artificial viscosity,
//   the pointer walk of for_row_neighbours) has 64 registers and 20 bytes of spill stores
//   outside the candidate loops; at 9 blocks it ran 0.6 % slower, at 10 (48 registers, 2h
//   spilled and reloaded in every pair body) 3.4 % slower. The laminar and cubic 3-D kernels
//   spill 70 to 160 bytes at 10.
// - 2-D with shifting (`_shift`), 8 blocks (FORCES_MIN_BLOCKS_2D_SHIFT): at 10 its sums spill
//   60 bytes in 48 registers; on the 2-D dam break at 1 M particles (H100) the shifting step
//   then cost 1.173 plain steps, at 8 blocks 1.148.
#define FORCES_MIN_BLOCKS_2D 10
#define FORCES_MIN_BLOCKS_2D_SHIFT 8
#define FORCES_MIN_BLOCKS_3D 8
// Each block also writes the maxima of the dt terms of its particles to partial[3 blockIdx.x]
// (the fused reduction, block_max3), so no pass over the arrays follows. Thread t runs fluid
// particle npb + t, in the order of the sort.
// The fluid kernels' arguments: those of every variant, then the walls' states (mDBC2, `_slip`)
// and the shifting sums with what decides whether a boundary stops them (`_shift`).
#define FLUID_ARGS_SLIP_0
#define FLUID_ARGS_SLIP_1 , const float4* wall
#define FLUID_ARGS_SHIFT_0
#define FLUID_ARGS_SHIFT_1                                                                                 \
    , float4* shift, const unsigned* idp, int shift_mode, unsigned fixed_ids, double coef_h, double tfs, double dim, \
        float* shift_partial
#define FLUID_WALL_0 nullptr
#define FLUID_WALL_1 wall
#define FLUID_SHIFT_0 nullptr, nullptr, 0, 0u, ShiftRate{}, &rate_i
#define FLUID_SHIFT_1 shift, idp, shift_mode, fixed_ids, ShiftRate{coef_h, tfs, dim}, &rate_i
// The block's largest shift rate into shift_partial[3 blockIdx.x] (reduce_partials result[3]).
#define FLUID_RATE_0
#define FLUID_RATE_1                                                \
    __syncthreads();                                                \
    block_max3(DtTerms{rate_i, 0.f, 0.f}, shift_partial + 3 * blockIdx.x);
#define FLUID_VARIANT(NAME, K, V, D, D3, AX, MINB, SLIP, SHIFT)                                            \
    extern "C" __global__ void __launch_bounds__(FORCES_BLOCK, MINB)                                     \
        NAME(const SphParams p, const float4* posc, const float4* velrho, const unsigned* begin_b,       \
             const unsigned* begin_f, const unsigned char* near_b, const float2* pterms, float4* acear,  \
             float* partial FLUID_ARGS_SLIP_##SLIP FLUID_ARGS_SHIFT_##SHIFT) {                           \
        const unsigned i = p.npb + blockIdx.x * blockDim.x + threadIdx.x;                                \
        DtTerms t = {0.f, 0.f, 0.f};                                                                     \
        float rate_i = 0.f;                                                                              \
        if (i < p.np)                                                                                    \
            t = fluid_forces<K, V, D, D3, AX, SLIP, SHIFT>(p, i, posc, velrho, begin_b, begin_f, near_b, \
                                                           pterms, acear, FLUID_WALL_##SLIP,             \
                                                           FLUID_SHIFT_##SHIFT);                         \
        block_max3(t, partial + 3 * blockIdx.x);                                                         \
        FLUID_RATE_##SHIFT                                                                               \
    }
// One variant a (kernel, viscosity, density diffusion, dimension, mDBC2 or not, shifting or
// not): `_2d` on the 2-D grid of one edge, `_3d` on the 3-D grid finer along x (device/cells.rs
// gpu_grid).
#define FLUID_DIM(K, KN, V, VN, D, DIM, D3, MINB, MINB_SHIFT)                                              \
    FLUID_VARIANT(fluid_forces_##KN##_##VN##_ddt##D##_##DIM, K, V, D, D3, D3, MINB, 0, 0)                  \
    FLUID_VARIANT(fluid_forces_##KN##_##VN##_ddt##D##_##DIM##_slip, K, V, D, D3, D3, MINB, 1, 0)           \
    FLUID_VARIANT(fluid_forces_##KN##_##VN##_ddt##D##_##DIM##_shift, K, V, D, D3, D3, MINB_SHIFT, 0, 1)    \
    FLUID_VARIANT(fluid_forces_##KN##_##VN##_ddt##D##_##DIM##_slip_shift, K, V, D, D3, D3, MINB_SHIFT, 1, 1)
#define FLUID_DIMS(K, KN, V, VN, D)                                                        \
    FLUID_DIM(K, KN, V, VN, D, 2d, false, FORCES_MIN_BLOCKS_2D, FORCES_MIN_BLOCKS_2D_SHIFT) \
    FLUID_DIM(K, KN, V, VN, D, 3d, true, FORCES_MIN_BLOCKS_3D, FORCES_MIN_BLOCKS_3D)
#define FLUID_DDT(K, KN, V, VN) \
    FLUID_DIMS(K, KN, V, VN, 0) FLUID_DIMS(K, KN, V, VN, 1) FLUID_DIMS(K, KN, V, VN, 2) FLUID_DIMS(K, KN, V, VN, 3)
FLUID_DDT(K_WENDLAND, wendland, V_ARTIFICIAL, artificial)
FLUID_DDT(K_WENDLAND, wendland, V_LAMINAR, laminar)
FLUID_DDT(K_CUBIC, cubic, V_ARTIFICIAL, artificial)
FLUID_DDT(K_CUBIC, cubic, V_LAMINAR, laminar)

// With the boundary's viscous-dt maxima in partial[3 blockIdx.x] (|a| and |v| count fluid only).
#define BOUND_VARIANT(NAME, K, D3, AX)                                                                    \
    extern "C" __global__ void NAME(const SphParams p, const float4* posc, const float4* velrho,          \
                                    const unsigned* begin_f, float4* acear, float* partial) {             \
        const unsigned i = blockIdx.x * blockDim.x + threadIdx.x;                                         \
        DtTerms t = {0.f, 0.f, 0.f};                                                                      \
        if (i < p.npb) t.c = fmaxf(0.f, bound_continuity<K, D3, AX>(p, i, posc, velrho, begin_f, acear)); \
        block_max3(t, partial + 3 * blockIdx.x);                                                          \
    }
BOUND_VARIANT(bound_continuity_wendland_2d, K_WENDLAND, false, false)
BOUND_VARIANT(bound_continuity_wendland_3d, K_WENDLAND, true, true)
BOUND_VARIANT(bound_continuity_cubic_2d, K_CUBIC, false, false)
BOUND_VARIANT(bound_continuity_cubic_3d, K_CUBIC, true, true)

// ---------------------------------------------------------------- fused reduction
// One pass over the particles of the pass (the force kernels' own blocks, or reduce_dt over
// the arrays for the two-phase kernels): max |a|^2 and max |v|^2 over the fluid, max
// viscous-dt term over all particles (none where viscdt is null: the force kernels' partials
// hold it); warp shuffles, then one partial per block. A second launch with one block over the
// partials gives the three numbers. copy (may be null): the periodic copies, left out of |a|
// and |v| (a copy at the outer edge of its band misses neighbours beyond it).
extern "C" __global__ void reduce_dt(const SphParams p, const float4* acear, const float4* velrho, const float* viscdt,
                                     const unsigned char* copy, float* partial) {
    DtTerms t = {0.f, 0.f, 0.f};
    for (unsigned i = blockIdx.x * blockDim.x + threadIdx.x; i < p.np; i += gridDim.x * blockDim.x) {
        if (viscdt != nullptr) t.c = fmaxf(t.c, viscdt[i]);
        if (i >= p.npb && (copy == nullptr || !copy[i])) {
            float4 q = acear[i], w = velrho[i];
            DtTerms u = dt_terms(q.x, q.y, q.z, w, 0.f);
            t.a = nan_max(t.a, u.a);
            t.v = fmaxf(t.v, u.v);
        }
    }
    block_max3(t, partial + 3 * blockIdx.x);
}
// The one block reads RP_UNROLL partials a thread before it takes their maxima, so that the
// loads of a thread are in flight together: the partials are in L2, and one block with one load
// in flight a thread waits one L2 latency for each of its n / blockDim partials (128 of them
// for the 2-D dam break's 32 K force blocks at 4 M particles: about 18 us a step at an L2
// latency of 140 ns, an estimate). The maxima are taken in the same order, so the same bits.
#define RP_UNROLL 8
// shift_partial (may be null): the fluid blocks' shift rates (the `_shift` kernels), their
// largest into result[3] in the same copy.
extern "C" __global__ void reduce_partials(unsigned n, const float* partial, float* result, const float* shift_partial,
                                           unsigned n_shift) {
    DtTerms t = {0.f, 0.f, 0.f};
    for (unsigned i0 = threadIdx.x; i0 < n; i0 += RP_UNROLL * blockDim.x) {
        float a[RP_UNROLL], v[RP_UNROLL], c[RP_UNROLL];
#pragma unroll
        for (int k = 0; k < RP_UNROLL; k++) {
            const unsigned i = i0 + k * blockDim.x;
            const bool in = i < n;
            a[k] = in ? partial[3 * i] : 0.f; v[k] = in ? partial[3 * i + 1] : 0.f; c[k] = in ? partial[3 * i + 2] : 0.f;
        }
#pragma unroll
        for (int k = 0; k < RP_UNROLL; k++) { t.a = nan_max(t.a, a[k]); t.v = nan_max(t.v, v[k]); t.c = nan_max(t.c, c[k]); }
    }
    block_max3(t, result);
    if (shift_partial == nullptr) return;  // uniform: a kernel argument
    DtTerms r = {0.f, 0.f, 0.f};
    for (unsigned i = threadIdx.x; i < n_shift; i += blockDim.x) r.a = nan_max(r.a, shift_partial[3 * i]);
    __syncthreads();
    float out[3];
    block_max3(r, out);
    if (threadIdx.x == 0) result[3] = out[0];
}

// ---------------------------------------------------------------- updates (numerics.md A9)
__device__ __forceinline__ unsigned char out_motive(const SphParams& p, double x, double y, double z, double dx, double dy,
                                                    double dz, float rho) {
    bool inside = x >= p.map_min[0] && x <= p.map_max[0] && z >= p.map_min[2] && z <= p.map_max[2] &&
                  (p.data2d || (y >= p.map_min[1] && y <= p.map_max[1]));
    if (!inside) return 1;
    if (!(rho >= p.rho_out_min && rho <= p.rho_out_max)) return 2;
    if (dx * dx + dy * dy + dz * dz > p.mov_limit2) return 3;
    return 0;
}

// Verlet: leapfrog or (euler != 0) Euler velocity and density, second-order position, of
// particle i < np. Returns whether it is fluid, with its new position and exclusion flag.
__device__ __forceinline__ bool verlet_particle(const SphParams& p, unsigned i, double dt, int euler, const float4* acear,
                                                double* pos, float4* velrho, float4* velrho_m1, unsigned char* out,
                                                double& x, double& y, double& z, unsigned char& o) {
    float4 v = velrho[i], m = velrho_m1[i], a = acear[i];
    float f = (float)(euler ? dt : 2.0 * dt);
    if (i < p.npb) {
        float prev = euler ? v.w : m.w;
        velrho_m1[i] = v;
        v.w = fmaxf(prev + f * a.w, p.rho0);
        velrho[i] = v;
        return false;
    }
    float gx = a.x + p.gravity[0], gy = a.y + p.gravity[1], gz = a.z + p.gravity[2];
    double ddx = dt * v.x + 0.5 * dt * dt * gx, ddy = dt * v.y + 0.5 * dt * dt * gy, ddz = dt * v.z + 0.5 * dt * dt * gz;
    float4 pv = euler ? v : m;
    float4 n = make_float4(pv.x + f * gx, pv.y + f * gy, pv.z + f * gz, pv.w + f * a.w);
    velrho_m1[i] = v;
    velrho[i] = n;
    x = pos[3 * i] + ddx; y = pos[3 * i + 1] + ddy; z = pos[3 * i + 2] + ddz;
    pos[3 * i] = x; pos[3 * i + 1] = y; pos[3 * i + 2] = z;
    o = out_motive(p, x, y, z, ddx, ddy, ddz, n.w);
    out[i] = o;
    return true;
}
// The tail of an update kernel that keys the fluid for the sort that follows (key not null):
// the sort key of fluid particle i at its new position (x, y, z) with exclusion flag o, as
// cell_keys would find them (sort_key: key[i - npb], counted in begin, zeroed before), and the
// blocks' fluid extents to box (may be null): the sort then reads no positions for its keys
// (cells.rs, fluid_keys_in_update). The update's blocks cover [0, np); every thread of a block
// must call it.
__device__ __forceinline__ void key_moved_fluid(const SphParams& p, unsigned i, bool fluid, double x, double y, double z,
                                                unsigned char o, unsigned* key, unsigned* begin, int* box) {
    if (key == nullptr) return;  // uniform: a kernel argument
    int gx = 0, gy = 0, gz = 0;
    if (fluid) {
        const unsigned k = o ? p.ncells : sort_key(p, false, x, y, z, gx, gy, gz);
        key[i - p.npb] = k;
        atomicAdd(&begin[k + 1], 1u);
    }
    store_block_box(fluid && !o, gx, gy, gz, box);
}
// The tail of an update kernel after which no sort comes (posc not null; device/kept.rs, the cell
// lists kept): fluid particle i stays in the cell it is listed in, posc[i] becomes its new
// position (x, y, z) relative to that cell, and an exclusion (o) is counted in *nout, so that
// the host sorts after all.
__device__ __forceinline__ void keep_moved_fluid(const SphParams& p, unsigned i, bool fluid, double x, double y, double z,
                                                 unsigned char o, float4* posc, unsigned* nout) {
    if (posc == nullptr || !fluid) return;
    if (o) {
        atomicAdd(nout, 1u);
        return;
    }
    const float code = posc[i].w;
    int cx, cy, cz;
    unpack_cell(p, code, cx, cy, cz);
    posc[i] = relative_to_cell(p, x, y, z, cx, cy, cz, __float_as_uint(code));
}
// Shifting (shift not null; cuda/shifting.cuh): fluid particle i's shift of the step, from the
// sums its force kernel left in shift[i] (.w NaN: stopped by a boundary neighbour, no shift)
// and its velocity v at that interaction (shifting_displacement over dt), added to its new
// position (x, y, z) and to pos, after its exclusion test (as the CPU's update).
__device__ __forceinline__ void add_shift(const float4* shift, float4 v, unsigned i, double dt, double coef_h,
                                          double tfs, double dim, float max_dist, double* pos, double& x, double& y,
                                          double& z) {
    if (shift == nullptr) return;  // uniform: a kernel argument
    const float4 s = shift[i];
    const float4 d = s.w != s.w ? make_float4(0.f, 0.f, 0.f, 0.f)
                                : shifting_displacement(s, v.x, v.y, v.z, dt, coef_h, tfs, dim, max_dist);
    x += (double)d.x; y += (double)d.y; z += (double)d.z;
    pos[3 * i] = x; pos[3 * i + 1] = y; pos[3 * i + 2] = z;
}
// The velocity of particle i at the interaction the update follows, which shifting takes
// (read only with shift not null, before the update overwrites it).
__device__ __forceinline__ float4 shift_velocity(const SphParams& p, const float4* shift, unsigned i,
                                                 const float4* velrho) {
    return shift != nullptr && i < p.np ? velrho[i] : make_float4(0.f, 0.f, 0.f, 0.f);
}
// The Verlet update of every particle, and with key not null the fluid's sort keys
// (key_moved_fluid), or with posc not null its cell-relative positions (keep_moved_fluid).
extern "C" __global__ void update_verlet(const SphParams p, double dt, int euler, const float4* acear, double* pos,
                                         float4* velrho, float4* velrho_m1, unsigned char* out, const float4* shift,
                                         double shift_coef_h, double shift_tfs, double shift_dim, float shift_max,
                                         unsigned* key, unsigned* begin, int* box, float4* posc, unsigned* nout) {
    const unsigned i = blockIdx.x * blockDim.x + threadIdx.x;
    double x = 0.0, y = 0.0, z = 0.0;
    unsigned char o = 0;
    const float4 v = shift_velocity(p, shift, i, velrho);
    const bool fluid = i < p.np && verlet_particle(p, i, dt, euler, acear, pos, velrho, velrho_m1, out, x, y, z, o);
    if (fluid) add_shift(shift, v, i, dt, shift_coef_h, shift_tfs, shift_dim, shift_max, pos, x, y, z);
    key_moved_fluid(p, i, fluid, x, y, z, o, key, begin, box);
    keep_moved_fluid(p, i, fluid, x, y, z, o, posc, nout);
}

// Symplectic predictor of particle i < np: saves velocity and density of state n, then half
// steps. Returns whether it is fluid, with its new position (the predictor excludes none).
__device__ __forceinline__ bool symplectic_pre_particle(const SphParams& p, unsigned i, double dt, const float4* acear,
                                                        double* pos, float4* velrho, float4* velrho_pre, double& x,
                                                        double& y, double& z) {
    float4 v = velrho[i], a = acear[i];
    velrho_pre[i] = v;
    float hf = (float)(0.5 * dt);
    if (i < p.npb) {
        v.w = fmaxf(v.w + hf * a.w, p.rho0);
        velrho[i] = v;
        return false;
    }
    double hdt = 0.5 * dt;
    x = pos[3 * i] + hdt * v.x; y = pos[3 * i + 1] + hdt * v.y; z = pos[3 * i + 2] + hdt * v.z;
    pos[3 * i] = x; pos[3 * i + 1] = y; pos[3 * i + 2] = z;
    velrho[i] = make_float4(v.x + hf * (a.x + p.gravity[0]), v.y + hf * (a.y + p.gravity[1]), v.z + hf * (a.z + p.gravity[2]),
                            v.w + hf * a.w);
    return true;
}
// The Symplectic predictor of every particle, and with key not null the fluid's sort keys
// (key_moved_fluid), or with posc not null its cell-relative positions (keep_moved_fluid).
extern "C" __global__ void update_symplectic_pre(const SphParams p, double dt, const float4* acear, double* pos,
                                                 float4* velrho, float4* velrho_pre, unsigned* key, unsigned* begin,
                                                 int* box, float4* posc, unsigned* nout) {
    const unsigned i = blockIdx.x * blockDim.x + threadIdx.x;
    double x = 0.0, y = 0.0, z = 0.0;
    const bool fluid = i < p.np && symplectic_pre_particle(p, i, dt, acear, pos, velrho, velrho_pre, x, y, z);
    key_moved_fluid(p, i, fluid, x, y, z, 0, key, begin, box);
    keep_moved_fluid(p, i, fluid, x, y, z, 0, posc, nout);
}
// Symplectic corrector of particle i < np. Returns whether it is fluid, with its new position
// and exclusion flag.
__device__ __forceinline__ bool symplectic_cor_particle(const SphParams& p, unsigned i, double dt, const float4* acear,
                                                        double* pos, float4* velrho, const float4* velrho_pre,
                                                        unsigned char* out, double& x, double& y, double& z,
                                                        unsigned char& o) {
    float4 vh = velrho[i], vn = velrho_pre[i], a = acear[i];
    float f = (float)dt;
    float eps = -a.w / vh.w * f;
    float rho1 = vn.w * (2.f - eps) / (2.f + eps);
    if (i < p.npb) {
        vn.w = fmaxf(rho1, p.rho0);
        velrho[i] = vn;
        return false;
    }
    float4 v1 = make_float4(vn.x + f * (a.x + p.gravity[0]), vn.y + f * (a.y + p.gravity[1]), vn.z + f * (a.z + p.gravity[2]), rho1);
    double ddx = 0.5 * dt * ((double)vn.x + (double)v1.x), ddy = 0.5 * dt * ((double)vn.y + (double)v1.y),
           ddz = 0.5 * dt * ((double)vn.z + (double)v1.z);
    // r^{n+1} = r^{n+1/2} + dt/2 v^{n+1} (= r^n + dt/2 (v^n + v^{n+1}); r^n is not kept).
    x = pos[3 * i] + 0.5 * dt * v1.x; y = pos[3 * i + 1] + 0.5 * dt * v1.y; z = pos[3 * i + 2] + 0.5 * dt * v1.z;
    pos[3 * i] = x; pos[3 * i + 1] = y; pos[3 * i + 2] = z;
    velrho[i] = v1;
    o = out_motive(p, x, y, z, ddx, ddy, ddz, rho1);
    out[i] = o;
    return true;
}
// The Symplectic corrector of every particle, and with key not null the fluid's sort keys
// (key_moved_fluid), or with posc not null its cell-relative positions (keep_moved_fluid).
extern "C" __global__ void update_symplectic_cor(const SphParams p, double dt, const float4* acear, double* pos,
                                                 float4* velrho, const float4* velrho_pre, unsigned char* out,
                                                 const float4* shift, double shift_coef_h, double shift_tfs,
                                                 double shift_dim, float shift_max, unsigned* key, unsigned* begin,
                                                 int* box, float4* posc, unsigned* nout) {
    const unsigned i = blockIdx.x * blockDim.x + threadIdx.x;
    double x = 0.0, y = 0.0, z = 0.0;
    unsigned char o = 0;
    const float4 v = shift_velocity(p, shift, i, velrho);
    const bool fluid = i < p.np && symplectic_cor_particle(p, i, dt, acear, pos, velrho, velrho_pre, out, x, y, z, o);
    if (fluid) add_shift(shift, v, i, dt, shift_coef_h, shift_tfs, shift_dim, shift_max, pos, x, y, z);
    key_moved_fluid(p, i, fluid, x, y, z, o, key, begin, box);
    keep_moved_fluid(p, i, fluid, x, y, z, o, posc, nout);
}

#include "multiphase.cuh"
#include "flume.cuh"
#include "mdbc.cuh"
#include "periodic.cuh"
#include "sps.cuh"

// mDBC (English et al. 2022; numerics.md A11.2; DualSPHysics 5.4 SlipMode 1): twins of
// src/physics/mdbc.rs and the ghost-node pass of the backend (src/backend/cpu/mdbc.rs).
// Included by sph.cu; the pass is launched only for Boundary=2 cases.

#define MDBC_DET_LIMIT 1e-3

// Twin of GhostSums: sum m_j W, sum m_j grad W and the moment matrix (double).
struct GhostSums {
    float rho;
    float grad[3];
    double a[4][4];
};

__device__ __forceinline__ void ghost_sums_zero(GhostSums& s) {
    s.rho = 0.f;
    for (int k = 0; k < 3; k++) s.grad[k] = 0.f;
    for (int i = 0; i < 4; i++)
        for (int j = 0; j < 4; j++) s.a[i][j] = 0.0;
}

// Twin of mdbc_ghost_pair: r = r_g - r_j, w = W_gj, fac = F_gj.
PHYS void mdbc_ghost_pair(GhostSums& s, const float r[3], float w, float fac, float mass, float rho_j) {
    const float g[3] = {fac * r[0], fac * r[1], fac * r[2]};
    s.rho += mass * w;
    for (int k = 0; k < 3; k++) s.grad[k] += mass * g[k];
    const float vol = mass / rho_j;
    const float vw = w * vol;
    const float vg[3] = {g[0] * vol, g[1] * vol, g[2] * vol};
    s.a[0][0] += (double)vw;
    for (int k = 0; k < 3; k++) s.a[0][k + 1] += (double)(r[k] * vw);
    for (int i = 0; i < 3; i++) {
        s.a[i + 1][0] += (double)vg[i];
        for (int k = 0; k < 3; k++) s.a[i + 1][k + 1] += (double)(r[k] * vg[i]);
    }
}

// Twin of cofactor: (-1)^(i+j) times the minor of m (N x N, N = 3 or 4) without row i and
// column j; m holds the rows and columns idx of the moment matrix.
template <int N>
__device__ __forceinline__ double mdbc_cofactor(const double m[N][N], int i, int j) {
    int rows[3], cols[3];
    int nr = 0, nc = 0;
    for (int r = 0; r < N; r++)
        if (r != i) rows[nr++] = r;
    for (int c = 0; c < N; c++)
        if (c != j) cols[nc++] = c;
#define E(r, c) m[rows[r]][cols[c]]
    double minor;
    if (N == 3) {
        minor = E(0, 0) * E(1, 1) - E(0, 1) * E(1, 0);
    } else {
        minor = E(0, 0) * (E(1, 1) * E(2, 2) - E(1, 2) * E(2, 1)) - E(0, 1) * (E(1, 0) * E(2, 2) - E(1, 2) * E(2, 0)) +
                E(0, 2) * (E(1, 0) * E(2, 1) - E(1, 1) * E(2, 0));
    }
#undef E
    return ((i + j) % 2 == 0) ? minor : -minor;
}

// Twin of solve: x = A^-1 b on the rows and columns idx (N of them); false when |det| is
// below MDBC_DET_LIMIT or not finite.
template <int N>
__device__ __forceinline__ bool mdbc_solve(const GhostSums& s, const double b[4], const int idx[N], double x[N]) {
    double m[N][N];
    for (int i = 0; i < N; i++)
        for (int j = 0; j < N; j++) m[i][j] = s.a[idx[i]][idx[j]];
    double det = 0.0;
    for (int j = 0; j < N; j++) det += m[0][j] * mdbc_cofactor<N>(m, 0, j);
    // Not NaN, not infinite and not below the limit (as the CPU twin).
    if (!(fabs(det) >= MDBC_DET_LIMIT && fabs(det) < 1e308)) return false;
    for (int i = 0; i < N; i++) {
        double acc = 0.0;
        for (int j = 0; j < N; j++) acc += mdbc_cofactor<N>(m, j, i) * b[idx[j]];
        x[i] = acc / det;
    }
    return true;
}

// Twin of mdbc_boundary_density: the boundary particle's density into *out; false (density
// left as it is) when sum V W is below threshold.
template <bool D3>
PHYS bool mdbc_boundary_density(const GhostSums& s, const float dpos[3], float threshold, float rho0, float* out) {
    const double sumwab = s.a[0][0];
    if ((float)sumwab < threshold) return false;
    const double b[4] = {(double)s.rho, (double)s.grad[0], (double)s.grad[1], (double)s.grad[2]};
    constexpr int N = D3 ? 4 : 3;
    const int idx3[3] = {0, 1, 3}, idx4[4] = {0, 1, 2, 3};
    const int* idx = D3 ? idx4 : idx3;
    double x[4];
    bool solved;
    if (D3) solved = mdbc_solve<4>(s, b, idx4, x);
    else solved = mdbc_solve<3>(s, b, idx3, x);
    float rho;
    if (solved) {
        const float rho_g = (float)x[0];
        float d = 0.f;
        for (int k = 1; k < N; k++) d += -(float)x[k] * dpos[idx[k] - 1];
        rho = rho_g + d;
    } else if (sumwab > 0.0) {
        rho = (float)((double)s.rho / sumwab);
    } else {
        rho = rho0;
    }
    *out = rho;
    return true;
}

// Check of the twins: groups of MDBC_CHECK_GROUP rows (8 floats each) are the neighbours of
// one ghost node: r_gj (3), rho_j, then in the group's first rows r_b - r_g (row 0, a[4..7)),
// the mass (row 0, a[7]), rho0 (row 1, a[7]) and the dimension, 2 or 3 (row 2, a[7]). A
// neighbour at |r| >= 2h adds nothing. out[group's first row] = rho_b (NaN: left as it is).
#define MDBC_CHECK_GROUP 24
extern "C" __global__ void mdbc_check(const KernelConsts k, unsigned n, const float* in, float* out) {
    const unsigned g = blockIdx.x * blockDim.x + threadIdx.x;
    if ((g + 1) * MDBC_CHECK_GROUP > n) return;
    const float* a = in + 8 * MDBC_CHECK_GROUP * g;
    const bool d3 = a[16 + 7] > 2.5f;
    GhostSums s;
    ghost_sums_zero(s);
    for (int q = 0; q < MDBC_CHECK_GROUP; q++) {
        const float* row = a + 8 * q;
        const float r[3] = {row[0], d3 ? row[1] : 0.f, row[2]};
        const float d = sqrtf(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
        if (d >= 2.f * k.h) continue;
        mdbc_ghost_pair(s, r, wendland_w(d, k), wendland_fac(d, k), a[7], row[3]);
    }
    const float dpos[3] = {a[4], d3 ? a[5] : 0.f, a[6]};
    float rho = __uint_as_float(0x7fc00000u);
    if (d3) mdbc_boundary_density<true>(s, dpos, 0.f, a[8 + 7], &rho);
    else mdbc_boundary_density<false>(s, dpos, 0.f, a[8 + 7], &rho);
    out[MDBC_CHECK_GROUP * g] = rho;
}

// The mDBC pass: boundary particle i (one thread each) with a ghost vector n (ghost[3 idp[i]],
// by id; zero: none) takes the density extrapolated from the fluid around r_i + n
// (numerics.md A11.2) into velrho[i].w, before pressure_terms reads it. The fluid's velrho is
// only read, so the pass is free of races.
template <int KERNEL, bool D3, bool AX>
__device__ __forceinline__ void mdbc_ghost_density(const SphParams& p, unsigned i, const double* __restrict__ pos,
                                                   const unsigned* __restrict__ idp, const float* __restrict__ ghost,
                                                   const float4* __restrict__ posc, const unsigned* __restrict__ begin_f,
                                                   float4* __restrict__ velrho, float threshold) {
    const unsigned id = idp[i];
    const float n[3] = {ghost[3 * id], ghost[3 * id + 1], ghost[3 * id + 2]};
    if (n[0] == 0.f && n[1] == 0.f && n[2] == 0.f) return;
    const double gx = pos[3 * i] + (double)n[0], gy = pos[3 * i + 1] + (double)n[1], gz = pos[3 * i + 2] + (double)n[2];
    const float4 gi = cell_position(p, gx, gy, gz);
    int cx, cy, cz;
    unpack_cell(p, gi.w, cx, cy, cz);
    GhostSums s;
    ghost_sums_zero(s);
    for_neighbours<D3, AX>(p, begin_f, posc, gi, cx, cy, cz, [&](unsigned j, float dx, float dy, float dz, float r2) {
        const float r[3] = {dx, D3 ? dy : 0.f, dz};
        const float d = sqrtf(r2);
        mdbc_ghost_pair(s, r, kw<KERNEL>(d, p.kernel), kfac<KERNEL>(d, p.kernel), p.mass_fluid, velrho[j].w);
    });
    const float dpos[3] = {-n[0], -n[1], -n[2]};
    float rho;
    if (mdbc_boundary_density<D3>(s, dpos, threshold, p.rho0, &rho)) velrho[i].w = rho;
}
#define MDBC_VARIANT(NAME, K, D3, AX)                                                                           \
    extern "C" __global__ void NAME(const SphParams p, const double* pos, const unsigned* idp, const float* ghost, \
                                    const float4* posc, const unsigned* begin_f, float4* velrho, float threshold) { \
        const unsigned i = blockIdx.x * blockDim.x + threadIdx.x;                                               \
        if (i < p.npb) mdbc_ghost_density<K, D3, AX>(p, i, pos, idp, ghost, posc, begin_f, velrho, threshold);  \
    }
MDBC_VARIANT(mdbc_ghost_density_wendland_2d, K_WENDLAND, false, false)
MDBC_VARIANT(mdbc_ghost_density_wendland_3d, K_WENDLAND, true, true)
MDBC_VARIANT(mdbc_ghost_density_cubic_2d, K_CUBIC, false, false)
MDBC_VARIANT(mdbc_ghost_density_cubic_3d, K_CUBIC, true, true)

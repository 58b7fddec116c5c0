// mDBC (English et al. 2022; numerics.md A11.2; DualSPHysics 5.4 SlipMode 1, and mDBC2's
// SlipMode 2 and 3): twins of src/physics/mdbc.rs and the ghost-node passes of the backend
// (src/backend/cpu/mdbc.rs). Included by sph.cu; the passes are launched only for Boundary=2
// cases, mdbc2_wall_state_* only for SlipMode 2 and 3.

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

// The fluid neighbours j of boundary particle i's ghost node r_i + n: f(j, r_g - r_j, W, F).
template <int KERNEL, bool D3, bool AX, typename F>
__device__ __forceinline__ void for_ghost_neighbours(const SphParams& p, unsigned i, const float n[3],
                                                     const double* __restrict__ pos, const float4* __restrict__ posc,
                                                     const unsigned* __restrict__ begin_f, F f) {
    const double gx = pos[3 * i] + (double)n[0], gy = pos[3 * i + 1] + (double)n[1], gz = pos[3 * i + 2] + (double)n[2];
    const float4 gi = cell_position(p, gx, gy, gz);
    int cx, cy, cz;
    unpack_cell(p, gi.w, cx, cy, cz);
    for_neighbours<D3, AX>(p, begin_f, posc, gi, cx, cy, cz, [&](unsigned j, float dx, float dy, float dz, float r2) {
        const float r[3] = {dx, D3 ? dy : 0.f, dz};
        const float d = sqrtf(r2);
        f(j, r, kw<KERNEL>(d, p.kernel), kfac<KERNEL>(d, p.kernel));
    });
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
    GhostSums s;
    ghost_sums_zero(s);
    for_ghost_neighbours<KERNEL, D3, AX>(p, i, n, pos, posc, begin_f, [&](unsigned j, const float r[3], float w, float fac) {
        mdbc_ghost_pair(s, r, w, fac, p.mass_fluid, velrho[j].w);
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

// ---------------------------------------------------------------- mDBC2 (SlipMode 2, 3)
#define MDBC2_SUMWAB_MIN 0.1f
#define MDBC2_COND_MAX 50.f
#define SLIP_NOSLIP 2
#define SLIP_FREESLIP 3

// Twin of Mdbc2Sums: GhostSums, the Shepard numerator of the velocity (double), with FO
// (the first-order ghost velocity) its first-order right-hand sides vel_grad[k][c] (double)
// and the neighbours' smallest and largest velocity components, and the submersion test.
// Without FO those are not used: the Shepard pass keeps its registers.
template <bool FO>
struct Mdbc2Sums {
    GhostSums base;
    double vel[3];
    double vel_grad[FO ? 3 : 1][3];
    float vel_min[FO ? 3 : 1], vel_max[FO ? 3 : 1];
    float submerged;
};

template <bool FO>
__device__ __forceinline__ void mdbc2_sums_zero(Mdbc2Sums<FO>& s) {
    ghost_sums_zero(s.base);
    for (int k = 0; k < 3; k++) s.vel[k] = 0.0;
    if (FO)
        for (int k = 0; k < 3; k++) {
            for (int c = 0; c < 3; c++) s.vel_grad[FO ? k : 0][c] = 0.0;
            s.vel_min[FO ? k : 0] = INFINITY;
            s.vel_max[FO ? k : 0] = -INFINITY;
        }
    s.submerged = 0.f;
}

// Twin of mdbc2_ghost_pair.
template <bool FO>
PHYS void mdbc2_ghost_pair(Mdbc2Sums<FO>& s, const float r[3], float w, float fac, float mass, float rho_j,
                           const float vel_j[3]) {
    mdbc_ghost_pair(s.base, r, w, fac, mass, rho_j);
    const float vol = mass / rho_j;
    const float vw = w * vol;
    s.submerged -= vol * (r[0] * (fac * r[0]) + r[1] * (fac * r[1]) + r[2] * (fac * r[2]));
    for (int k = 0; k < 3; k++) s.vel[k] += (double)(vw * vel_j[k]);
    if (FO)
        for (int k = 0; k < 3; k++) {
            const float vg = (fac * r[k]) * vol;
            for (int c = 0; c < 3; c++) s.vel_grad[FO ? k : 0][c] += (double)(vg * vel_j[c]);
            s.vel_min[FO ? k : 0] = fminf(s.vel_min[FO ? k : 0], vel_j[k]);
            s.vel_max[FO ? k : 0] = fmaxf(s.vel_max[FO ? k : 0], vel_j[k]);
        }
}

// Twin of inf_norm.
template <int N>
__device__ __forceinline__ float mdbc2_inf_norm(const double m[N][N]) {
    float best = 0.f;
    for (int i = 0; i < N; i++) {
        double row = 0.0;
        for (int j = 0; j < N; j++) row += fabs(m[i][j]);
        best = fmaxf(best, (float)row);
    }
    return best;
}

// Twin of first_order_row: false where |det| < MDBC_DET_LIMIT or the scaled condition number
// exceeds MDBC2_COND_MAX; else the first row of the inverse, scattered to the entries idx,
// into row[4].
template <int N>
__device__ __forceinline__ bool first_order_row(const GhostSums& s, const int idx[N], float dp, double row[4]) {
    double m[N][N];
    for (int i = 0; i < N; i++)
        for (int j = 0; j < N; j++) m[i][j] = s.a[idx[i]][idx[j]];
    double det = 0.0;
    for (int j = 0; j < N; j++) det += m[0][j] * mdbc_cofactor<N>(m, 0, j);
    if (!(fabs(det) >= MDBC_DET_LIMIT && fabs(det) < 1e308)) return false;
    double inv[N][N];
    for (int i = 0; i < N; i++)
        for (int j = 0; j < N; j++) inv[i][j] = mdbc_cofactor<N>(m, j, i) / det;
    const float cond = (dp * dp) * mdbc2_inf_norm<N>(m) * mdbc2_inf_norm<N>(inv);
    if (!(cond <= MDBC2_COND_MAX)) return false;
    for (int c = 0; c < 4; c++) row[c] = 0.0;
    for (int j = 0; j < N; j++) row[idx[j]] = inv[0][j];
    return true;
}

// Twin of mdbc2_first_order_row.
template <bool D3>
PHYS bool mdbc2_first_order_row(const GhostSums& s, float dp, double row[4]) {
    if ((float)s.a[0][0] < MDBC2_SUMWAB_MIN) return false;
    const int idx3[3] = {0, 1, 3}, idx4[4] = {0, 1, 2, 3};
    return D3 ? first_order_row<4>(s, idx4, dp, row) : first_order_row<3>(s, idx3, dp, row);
}

// Twin of first_order_value.
PHYS float first_order_value(const double row[4], const double b[4]) {
    double v = 0.0;
    for (int c = 0; c < 4; c++) v += row[c] * b[c];
    return (float)v;
}

// Twin of ghost_density_of_fit (fit: whether row holds one).
PHYS float ghost_density_of_fit(const GhostSums& s, bool fit, const double row[4], float rho0) {
    const double sumwab = s.a[0][0];
    const float shepard = (float)((double)s.rho / sumwab);
    if ((float)sumwab < MDBC2_SUMWAB_MIN) return fmaxf(shepard, rho0);
    const double b[4] = {(double)s.rho, (double)s.grad[0], (double)s.grad[1], (double)s.grad[2]};
    return fit ? first_order_value(row, b) : shepard;
}

// Twin of mdbc2_ghost_density.
template <bool D3>
PHYS float mdbc2_ghost_density(const GhostSums& s, float dp, float rho0) {
    double row[4];
    const bool fit = mdbc2_first_order_row<D3>(s, dp, row);
    return ghost_density_of_fit(s, fit, row, rho0);
}

// Twin of mdbc2_ghost_velocity.
template <bool D3, bool FO>
PHYS void mdbc2_ghost_velocity(const Mdbc2Sums<FO>& s, bool fit, const double row[4], float v_g[3]) {
    const double a11 = s.base.a[0][0];
    for (int c = 0; c < 3; c++) {
        if (c == 1 && !D3) {
            v_g[c] = 0.f;
        } else if (FO && fit) {
            const double b[4] = {s.vel[c], s.vel_grad[0][c], s.vel_grad[FO ? 1 : 0][c], s.vel_grad[FO ? 2 : 0][c]};
            v_g[c] = fminf(fmaxf(first_order_value(row, b), s.vel_min[FO ? c : 0]), s.vel_max[FO ? c : 0]);
        } else {
            v_g[c] = (float)(s.vel[c] / a11);
        }
    }
}

// Twin of mdbc2_pressure_clone.
template <bool D3>
PHYS float mdbc2_pressure_clone(float rho_g, const float nor[3], const float g_minus_a[3], const float dpos[3], float cs0,
                                float rho0) {
    const float y = D3 ? 1.f : 0.f;
    const float norm = sqrtf(nor[0] * nor[0] + y * nor[1] * nor[1] + nor[2] * nor[2]);
    const float n[3] = {nor[0] / norm, y * nor[1] / norm, nor[2] / norm};
    const float p_g = cs0 * cs0 * (rho_g - rho0);
    const float normpos = dpos[0] * n[0] + y * dpos[1] * n[1] + dpos[2] * n[2];
    const float normforce = rho0 * (g_minus_a[0] * n[0] + y * g_minus_a[1] * n[1] + g_minus_a[2] * n[2]);
    const float p_b = p_g + normforce * normpos;
    return rho0 + p_b / (cs0 * cs0);
}

// Twin of wall_tangential_velocity.
PHYS void wall_tangential_velocity(const float nor[3], const float v[3], float t[3]) {
    const float norm = sqrtf(nor[0] * nor[0] + nor[1] * nor[1] + nor[2] * nor[2]);
    const float n[3] = {nor[0] / norm, nor[1] / norm, nor[2] / norm};
    const float vn = v[0] * n[0] + v[1] * n[1] + v[2] * n[2];
    for (int k = 0; k < 3; k++) t[k] = v[k] - vn * n[k];
}

// Twin of mdbc2_wall_state: the boundary particle's density into *rho, its wall state
// (tangential velocity, on) into *wall.
template <bool D3, bool FO>
PHYS void mdbc2_wall_state(const Mdbc2Sums<FO>& s, int mode, const float nor[3], const float v_w[3], const float a_w[3],
                           const float gravity[3], float dp, float cs0, float rho0, float* rho, float4* wall) {
    float t[3];
    if (!(s.submerged > 0.f)) {
        wall_tangential_velocity(nor, v_w, t);
        *rho = rho0;
        *wall = make_float4(t[0], t[1], t[2], 0.f);
        return;
    }
    double row[4];
    const bool fit = mdbc2_first_order_row<D3>(s.base, dp, row);
    const float rho_g = ghost_density_of_fit(s.base, fit, row, rho0);
    const float g_minus_a[3] = {gravity[0] - a_w[0], gravity[1] - a_w[1], gravity[2] - a_w[2]};
    const float dpos[3] = {-nor[0], -nor[1], -nor[2]};
    *rho = mdbc2_pressure_clone<D3>(rho_g, nor, g_minus_a, dpos, cs0, rho0);
    float v_g[3];
    mdbc2_ghost_velocity<D3, FO>(s, fit, row, v_g);
    float v_b[3];
    for (int k = 0; k < 3; k++) v_b[k] = mode == SLIP_FREESLIP ? v_g[k] : v_w[k] + v_w[k] - v_g[k];
    wall_tangential_velocity(nor, v_b, t);
    *wall = make_float4(t[0], t[1], t[2], 1.f);
}

// Check of the mDBC2 twins: groups of MDBC_CHECK_GROUP rows of 8 floats, as mdbc_check, each
// row r_gj (3), rho_j, v_j (3), unused; the group's first rows also hold in their last float the
// mass (row 0), rho0 (row 1), the dimension (row 2), the mode (row 3), dp (row 4), cs0 (row 5),
// and in row 6 .. 8 the vector to the ghost node, the wall's velocity and g - a_w (the first
// three floats of each, the row's neighbour then taken as absent; row 6's last float 1 for the
// first-order ghost velocity, 0 for Shepard's). out[8 group ..] = rho_b and the wall state (4),
// then the submersion sum, the ghost density and 1 where the first-order velocity was taken.
template <bool FO>
__device__ __forceinline__ void mdbc2_check_group(const KernelConsts& k, const float* a, float* o) {
    const bool d3 = a[16 + 7] > 2.5f;
    Mdbc2Sums<FO> s;
    mdbc2_sums_zero(s);
    for (int q = 0; q < MDBC_CHECK_GROUP; q++) {
        if (q >= 6 && q <= 8) continue;
        const float* row = a + 8 * q;
        const float r[3] = {row[0], d3 ? row[1] : 0.f, row[2]};
        const float d = sqrtf(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
        if (d >= 2.f * k.h) continue;
        const float v[3] = {row[4], row[5], row[6]};
        mdbc2_ghost_pair<FO>(s, r, wendland_w(d, k), wendland_fac(d, k), a[7], row[3], v);
    }
    const float nor[3] = {a[48], d3 ? a[49] : 0.f, a[50]};
    const float v_w[3] = {a[56], a[57], a[58]};
    const float g_a[3] = {a[64], a[65], a[66]};
    const float zero[3] = {0.f, 0.f, 0.f};
    const int mode = (int)a[24 + 7];
    const float dp = a[32 + 7], cs0 = a[40 + 7], rho0 = a[8 + 7];
    float rho;
    float4 w;
    if (d3) mdbc2_wall_state<true, FO>(s, mode, nor, v_w, zero, g_a, dp, cs0, rho0, &rho, &w);
    else mdbc2_wall_state<false, FO>(s, mode, nor, v_w, zero, g_a, dp, cs0, rho0, &rho, &w);
    o[0] = rho; o[1] = w.x; o[2] = w.y; o[3] = w.z; o[4] = w.w;
    o[5] = s.submerged;
    o[6] = (s.submerged > 0.f) ? (d3 ? mdbc2_ghost_density<true>(s.base, dp, rho0) : mdbc2_ghost_density<false>(s.base, dp, rho0))
                               : rho0;
    double row[4];
    const bool fit = d3 ? mdbc2_first_order_row<true>(s.base, dp, row) : mdbc2_first_order_row<false>(s.base, dp, row);
    o[7] = (FO && s.submerged > 0.f && fit) ? 1.f : 0.f;
}
extern "C" __global__ void mdbc2_check(const KernelConsts k, unsigned n, const float* in, float* out) {
    const unsigned g = blockIdx.x * blockDim.x + threadIdx.x;
    if ((g + 1) * MDBC_CHECK_GROUP > n) return;
    const float* a = in + 8 * MDBC_CHECK_GROUP * g;
    if (a[48 + 7] > 0.5f) mdbc2_check_group<true>(k, a, out + 8 * g);
    else mdbc2_check_group<false>(k, a, out + 8 * g);
}

// The mDBC2 pass: boundary particle i (one thread each) with a ghost vector n (by id; zero:
// none, the particle keeps DBC, its own velocity and on) takes its density into velrho[i].w
// and its wall state into wall[i]; its wall velocity is its own (velrho[i].xyz, that of its
// body), its acceleration that of its body's last move in `bodies`. Fluid velrho is only read.
// FO: the ghost node's first-order velocity (MdbcGhostVelocity 1), else Shepard's.
template <int KERNEL, bool D3, bool AX, bool FO>
__device__ __forceinline__ void mdbc2_wall_pass(const SphParams& p, unsigned i, const double* __restrict__ pos,
                                                const unsigned* __restrict__ idp, const float* __restrict__ ghost,
                                                const float4* __restrict__ posc, const unsigned* __restrict__ begin_f,
                                                float4* __restrict__ velrho, float4* __restrict__ wall,
                                                const BodySteps& bodies, int mode, float dp) {
    const unsigned id = idp[i];
    const float4 vi = velrho[i];
    const float v_w[3] = {vi.x, vi.y, vi.z};
    const float n[3] = {ghost[3 * id], ghost[3 * id + 1], ghost[3 * id + 2]};
    if (n[0] == 0.f && n[1] == 0.f && n[2] == 0.f) {
        wall[i] = make_float4(vi.x, vi.y, vi.z, 1.f);
        return;
    }
    Mdbc2Sums<FO> s;
    mdbc2_sums_zero(s);
    for_ghost_neighbours<KERNEL, D3, AX>(p, i, n, pos, posc, begin_f, [&](unsigned j, const float r[3], float w, float fac) {
        const float4 vj = velrho[j];
        const float v[3] = {vj.x, vj.y, vj.z};
        mdbc2_ghost_pair<FO>(s, r, w, fac, p.mass_fluid, vj.w, v);
    });
    float a_w[3] = {0.f, 0.f, 0.f};
    for (int b = 0; b < bodies.n; b++)
        if (id >= bodies.begin[b] && id < bodies.end[b])
            for (int k = 0; k < 3; k++) a_w[k] = bodies.acc[b][k];
    float rho;
    float4 w;
    mdbc2_wall_state<D3, FO>(s, mode, n, v_w, a_w, p.gravity, dp, p.cs0, p.rho0, &rho, &w);
    velrho[i].w = rho;
    wall[i] = w;
}
#define MDBC2_VARIANT(NAME, K, D3, AX, FO)                                                                        \
    extern "C" __global__ void NAME(const SphParams p, const double* pos, const unsigned* idp, const float* ghost,   \
                                    const float4* posc, const unsigned* begin_f, float4* velrho, float4* wall,      \
                                    const BodySteps bodies, int mode, float dp) {                                  \
        const unsigned i = blockIdx.x * blockDim.x + threadIdx.x;                                                 \
        if (i < p.npb)                                                                                            \
            mdbc2_wall_pass<K, D3, AX, FO>(p, i, pos, idp, ghost, posc, begin_f, velrho, wall, bodies, mode, dp); \
    }
MDBC2_VARIANT(mdbc2_wall_state_wendland_2d, K_WENDLAND, false, false, true)
MDBC2_VARIANT(mdbc2_wall_state_wendland_3d, K_WENDLAND, true, true, true)
MDBC2_VARIANT(mdbc2_wall_state_cubic_2d, K_CUBIC, false, false, true)
MDBC2_VARIANT(mdbc2_wall_state_cubic_3d, K_CUBIC, true, true, true)
MDBC2_VARIANT(mdbc2_wall_state_shepard_wendland_2d, K_WENDLAND, false, false, false)
MDBC2_VARIANT(mdbc2_wall_state_shepard_wendland_3d, K_WENDLAND, true, true, false)
MDBC2_VARIANT(mdbc2_wall_state_shepard_cubic_2d, K_CUBIC, false, false, false)
MDBC2_VARIANT(mdbc2_wall_state_shepard_cubic_3d, K_CUBIC, true, true, false)

// Periodic boundaries (numerics.md A13): the CUDA twins of src/neighbour/periodic.rs and the
// kernels that rebuild the periodic copies before each sort (device/periodic.rs): the copies
// of the last sort are dropped, the particles that crossed a face are wrapped, and each
// particle within the band of a face is followed by its copies, in the particles' order:
//   periodic_count   one count a particle (0 for a copy, 1 + its copies otherwise);
//   scan_*           their exclusive prefix sums (the sort's scan, over n + 1 counts);
//   periodic_totals  the new boundary count and total;
//   periodic_scatter the source and image of every new slot;
//   periodic_gather_pos (then the sort's gathers) the arrays in the new order.
// Between sorts, where the cell lists are kept, the copies follow their particles
// (periodic_offsets after each sort, periodic_refresh after each update).

// The twin of periodic_wrap (src/neighbour/periodic.rs): back into [lo, hi) along each
// periodic axis, adding inc[k] beyond the upper face and subtracting it below the lower one.
__device__ __forceinline__ void periodic_wrap(const PeriodicConsts& c, double q[3]) {
    for (int k = 0; k < 3; k++) {
        if (!c.axes[k]) continue;
        const double s = q[k] >= c.hi[k] ? 1.0 : (q[k] < c.lo[k] ? -1.0 : 0.0);
        if (s != 0.0)
            for (int a = 0; a < 3; a++) q[a] += s * c.inc[k][a];
    }
}

// The twin of all_periodic_images: every copy of a particle at q (inside [lo, hi)) by the band
// rule, in the same order; writes them to img and returns how many (at most
// PERIODIC_MAX_IMAGES).
#define PERIODIC_MAX_IMAGES 7
__device__ __forceinline__ int all_periodic_images(const PeriodicConsts& c, const double q[3],
                                                   double img[PERIODIC_MAX_IMAGES][3]) {
    int n = 0;
    for (int k = 0; k < 3; k++) {
        if (!c.axes[k]) continue;
        const int found = n;
        for (int m = 0; m <= found; m++) {
            double r[3];
            for (int a = 0; a < 3; a++) r[a] = m == 0 ? q[a] : img[m - 1][a];
            double s;
            if (r[k] < c.lo[k] + c.band) s = -1.0;
            else if (r[k] >= c.hi[k] - c.band) s = 1.0;
            else continue;
            if (n < PERIODIC_MAX_IMAGES) {
                for (int a = 0; a < 3; a++) img[n][a] = r[a] + s * c.inc[k][a];
                n++;
            }
        }
    }
    return n;
}

// The twin of periodic_images: the copies of all_periodic_images inside the box keep_min ..
// keep_max, in their order, moved to the front of img; returns how many.
__device__ __forceinline__ int periodic_images(const PeriodicConsts& c, const double q[3],
                                               double img[PERIODIC_MAX_IMAGES][3]) {
    const int n = all_periodic_images(c, q, img);
    int kept = 0;
    for (int m = 0; m < n; m++) {
        bool in = true;
        for (int a = 0; a < 3; a++) in = in && img[m][a] >= c.keep_min[a] && img[m][a] <= c.keep_max[a];
        if (in) {
            for (int a = 0; a < 3; a++) img[kept][a] = img[m][a];
            kept++;
        }
    }
    return kept;
}

// count[i + 1] for particle i < n: 0 for a copy of the last sort, else 1 plus its copies
// (none for an excluded particle); count[n + 1] = 0, so that the scan over n + 1 counts ends
// with the total. Wraps the positions of the particles in place.
extern "C" __global__ void periodic_count(const PeriodicConsts c, unsigned n, double* pos, const unsigned char* copy,
                                          const unsigned char* out, unsigned* count) {
    const unsigned i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i == n) count[n + 1] = 0u;
    if (i >= n) return;
    if (copy[i]) {
        count[i + 1] = 0u;
        return;
    }
    double q[3] = {pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]};
    periodic_wrap(c, q);
    for (int a = 0; a < 3; a++) pos[3 * i + a] = q[a];
    double img[PERIODIC_MAX_IMAGES][3];
    count[i + 1] = 1u + (out[i] ? 0u : (unsigned)periodic_images(c, q, img));
}

// After the scan (start[i + 1] = the first new slot of particle i): totals[0] = the new
// boundary count (the first slot of the first fluid particle npb), totals[1] = the new total.
extern "C" __global__ void periodic_totals(unsigned n, unsigned npb, const unsigned* start, unsigned* totals) {
    if (blockIdx.x * blockDim.x + threadIdx.x != 0) return;
    totals[0] = start[npb + 1];
    totals[1] = start[n + 1];
}

// perm[s] = the particle whose slot or copy s is, image[s] = 0 for the particle itself, k for
// its k-th copy.
extern "C" __global__ void periodic_scatter(unsigned n, const unsigned* start, unsigned* perm, unsigned char* image) {
    const unsigned i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i >= n) return;
    const unsigned s = start[i + 1], e = start[i + 2];
    for (unsigned k = 0; s + k < e; k++) {
        perm[s + k] = i;
        image[s + k] = (unsigned char)k;
    }
}

// The positions in the new order (slot s: its particle's, or that particle's copy image[s]
// as periodic_images gives it), and copy[s] = whether it is a copy.
extern "C" __global__ void periodic_gather_pos(const PeriodicConsts c, unsigned total, const unsigned* perm,
                                               const unsigned char* image, const double* pos, double* dst,
                                               unsigned char* copy) {
    const unsigned s = blockIdx.x * blockDim.x + threadIdx.x;
    if (s >= total) return;
    const unsigned i = perm[s], k = image[s];
    double q[3] = {pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]};
    if (k > 0) {
        double img[PERIODIC_MAX_IMAGES][3];
        periodic_images(c, q, img);
        for (int a = 0; a < 3; a++) q[a] = img[k - 1][a];
    }
    for (int a = 0; a < 3; a++) dst[3 * s + a] = q[a];
    copy[s] = k > 0;
}

// index[idp[i]] = i for the particles i < n that are not copies (after a sort; n = npb: the
// boundary's alone).
extern "C" __global__ void periodic_index(unsigned n, const unsigned* idp, const unsigned char* copy, unsigned* index) {
    const unsigned i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i < n && !copy[i]) index[idp[i]] = i;
}

// After a sort and periodic_index over every particle: delta[3 i ..] = the offset of copy i from
// its particle, which periodic_refresh adds to the particle's position between sorts.
extern "C" __global__ void periodic_offsets(unsigned n, const unsigned* idp, const unsigned char* copy,
                                            const unsigned* index, const double* pos, double* delta) {
    const unsigned i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i >= n || !copy[i]) return;
    const unsigned s = index[idp[i]];
    for (int a = 0; a < 3; a++) delta[3 * i + a] = pos[3 * i + a] - pos[3 * s + a];
}

// Between sorts (cell lists kept, device/kept.rs), after each update: every copy takes its
// particle's state as a rebuild would give it, the position moved by its offset, the velocity
// and density, the previous state (prev) and the SPS stresses (tau not null); a fluid copy also
// its position relative to its listed cell (as keep_moved_fluid writes it). What the copy's
// own update made of its neighbours (none beyond the band's outer edge) is overwritten so.
extern "C" __global__ void periodic_refresh(const SphParams p, const unsigned* idp, const unsigned char* copy,
                                            const unsigned* index, const double* delta, double* pos, float4* velrho,
                                            float4* prev, float* tau, float4* posc) {
    const unsigned i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i >= p.np || !copy[i]) return;
    const unsigned s = index[idp[i]];
    const double x = pos[3 * s] + delta[3 * i], y = pos[3 * s + 1] + delta[3 * i + 1],
                 z = pos[3 * s + 2] + delta[3 * i + 2];
    pos[3 * i] = x; pos[3 * i + 1] = y; pos[3 * i + 2] = z;
    velrho[i] = velrho[s];
    prev[i] = prev[s];
    if (tau != nullptr)  // uniform: a kernel argument
        for (int k = 0; k < 6; k++) tau[6 * i + k] = tau[6 * s + k];
    if (i < p.npb) return;
    const float code = posc[i].w;
    int cx, cy, cz;
    unpack_cell(p, code, cx, cy, cz);
    posc[i] = relative_to_cell(p, x, y, z, cx, cy, cz, __float_as_uint(code));
}

// The boundary copies take their particle's density (after the mDBC pass, which computes each
// from its own neighbours and misses those beyond the band's outer edge).
extern "C" __global__ void periodic_copy_bound_density(unsigned npb, const unsigned* idp, const unsigned char* copy,
                                                       const unsigned* index, float4* velrho) {
    const unsigned i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i < npb && copy[i]) velrho[i].w = velrho[index[idp[i]]].w;
}

// The boundary copies take their particle's mDBC2 wall state (after the mDBC2 pass).
extern "C" __global__ void periodic_copy_bound_wall(unsigned npb, const unsigned* idp, const unsigned char* copy,
                                                    const unsigned* index, float4* wall) {
    const unsigned i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i < npb && copy[i]) wall[i] = wall[index[idp[i]]];
}

// ids with those of the copies replaced by 0xffffffff (in no id range): for the force gauges,
// which sum over the boundary particles by id.
extern "C" __global__ void periodic_mask_ids(unsigned n, const unsigned* idp, const unsigned char* copy, unsigned* dst) {
    const unsigned i = blockIdx.x * blockDim.x + threadIdx.x;
    if (i < n) dst[i] = copy[i] ? 0xffffffffu : idp[i];
}

// The pair of twins on random positions (gpu-check): in[4 t .. 4 t + 3] = (x, y, z, unused),
// out[24 t ..] = the wrapped position (3), the number of copies (1) and up to 7 copies' x, y, z
// relative to the wrapped position (20: 6 copies in full and the seventh's x and y; the
// seventh copy arises only where all three axes are periodic).
extern "C" __global__ void periodic_check(const PeriodicConsts c, unsigned n, const double* in, double* out) {
    const unsigned t = blockIdx.x * blockDim.x + threadIdx.x;
    if (t >= n) return;
    double q[3] = {in[4 * t], in[4 * t + 1], in[4 * t + 2]};
    periodic_wrap(c, q);
    double img[PERIODIC_MAX_IMAGES][3];
    const int m = periodic_images(c, q, img);
    double* o = out + 24 * t;
    for (int a = 0; a < 3; a++) o[a] = q[a];
    o[3] = (double)m;
    for (int j = 0; j < 20; j++) o[4 + j] = j / 3 < m ? img[j / 3][j % 3] - q[j % 3] : 0.0;
}

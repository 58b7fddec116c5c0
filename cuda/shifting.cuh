// Particle shifting (numerics.md A8): the CUDA twins of src/physics/shifting.rs. The fluid
// kernels' `_shift` variants sum each fluid particle's terms with its forces (sph.cu
// fluid_forces); the Verlet update and the Symplectic corrector turn them into the shift of
// the step (shifting_displacement, in sph.cu add_shift) and add it to its position.

// The twin of shifting_pair: grad C += V_j g, div r -= V_j r_ij . g.
PHYS void shifting_pair(float4& s, float vol_j, float rx, float ry, float rz, float gx, float gy, float gz) {
    s.x += vol_j * gx;
    s.y += vol_j * gy;
    s.z += vol_j * gz;
    s.w -= vol_j * (rx * gx + ry * gy + rz * gz);
}

// The shifting constants the force kernels' bound on the shift takes, by value.
struct ShiftRate {
    double coef_h, tfs, dim;
};

// A bound on |shifting_displacement(s, v, dt, ...)| / dt before its clamp: A h |v| f |grad C|,
// f the free-surface factor (0 below tfs), rounded up by 1e-6 (the displacement's own sums
// are in double).
PHYS float shifting_rate_bound(float4 s, float vx, float vy, float vz, const ShiftRate& c) {
    const double x = vx, y = vy, z = vz;
    double r = c.coef_h * sqrt(x * x + y * y + z * z);
    if (c.tfs != 0.0) {
        const double divr = s.w;
        r = divr < c.tfs ? 0.0 : r * (divr - c.tfs) / (c.dim - c.tfs);
    }
    const double g = sqrt((double)s.x * s.x + (double)s.y * s.y + (double)s.z * s.z);
    return (float)(fabs(r) * g * (1.0 + 1e-6));
}

// The twin of shifting_displacement: A h |v| dt grad C s, each component within +-max_dist.
PHYS float4 shifting_displacement(float4 s, float vx, float vy, float vz, double dt, double coef_h, double tfs,
                                  double dim, float max_dist) {
    const double x = vx, y = vy, z = vz;
    double umagn = dt * coef_h * sqrt(x * x + y * y + z * z);
    if (tfs != 0.0) {
        const double divr = s.w;
        umagn = divr < tfs ? 0.0 : umagn * (divr - tfs) / (dim - tfs);
    }
    const float a = fminf(fmaxf((float)((double)s.x * umagn), -max_dist), max_dist);
    const float b = fminf(fmaxf((float)((double)s.y * umagn), -max_dist), max_dist);
    const float c = fminf(fmaxf((float)((double)s.z * umagn), -max_dist), max_dist);
    return make_float4(a, b, c, 0.f);
}

// The twins on random rows of 16 doubles (gpu-check): in = (vol_j, r[3], g[3], sums[4],
// v[3], dt, unused); out = 8: the sums after the pair (4) and the shift of the given sums (4).
extern "C" __global__ void shifting_check(double coef_h, double tfs, double dim, float max_dist, unsigned n,
                                          const double* in, double* out) {
    const unsigned t = blockIdx.x * blockDim.x + threadIdx.x;
    if (t >= n) return;
    const double* r = in + 16 * t;
    float4 s = make_float4((float)r[7], (float)r[8], (float)r[9], (float)r[10]);
    const float4 d = shifting_displacement(s, (float)r[11], (float)r[12], (float)r[13], r[14], coef_h, tfs, dim, max_dist);
    shifting_pair(s, (float)r[0], (float)r[1], (float)r[2], (float)r[3], (float)r[4], (float)r[5], (float)r[6]);
    double* o = out + 8 * t;
    o[0] = s.x; o[1] = s.y; o[2] = s.z; o[3] = s.w;
    o[4] = d.x; o[5] = d.y; o[6] = d.z; o[7] = d.w;
}

/* Parameter block shared by the host (Rust, src/backend/cuda/params.rs mirrors it with the
 * same layout; a test checks sizes and offsets) and the CUDA kernels. Doubles first so that
 * C and Rust agree on the layout without padding surprises. */
#ifndef SPHYRNA_SPH_PARAMS_H
#define SPHYRNA_SPH_PARAMS_H

/* Kernel constants (src/physics/kernel.rs KernelConsts). */
typedef struct KernelConsts {
    float h;
    float alpha;
    float w_dp;
} KernelConsts;

typedef struct SphParams {
    double map_min[3];   /* lower corner of the cell grid and domain */
    double map_max[3];   /* upper corner of the domain (exclusion) */
    double cell_size;    /* cell edge across the rows (y, z): 2h / reach */
    double cell_size_x;  /* cell edge along the rows (x): 2h / reach_x */
    double mov_limit2;   /* (0.9 cell)^2, largest displacement per step squared */
    KernelConsts kernel;
    float h, fourh2, eta2, cs0, rho0, b, gamma, inv_gamma;
    float mass_fluid, mass_bound, visco, visco_bound, ddt_kh_cs0, ddt_gz;
    float gravity[3];
    float rho_out_min, rho_out_max;
    int ncx, ncy, ncz;   /* cells per axis */
    unsigned int ncells; /* ncx*ncy*ncz */
    unsigned int bits_x, bits_y; /* packed cell code: cx | cy << bits_x | cz << (bits_x+bits_y) */
    unsigned int npb;    /* boundary particles (first in the arrays) */
    unsigned int np;     /* particles in the arrays */
    int data2d;
    int reach;           /* cells searched on each side across the rows (support 2h = reach cells) */
    int reach_x;         /* the same along x: 2h = reach_x cells of cell_size_x */
    int cell_off[3];     /* cell window (ncx x ncy x ncz cells): its first cell in the full grid */
    int gn[3];           /* cells per axis of the full grid over the domain */
    float edge_x;        /* cell_size_x rounded to float: the pair loops' edge along x */
    float skin;          /* 0 after a fluid sort, else how far a fluid particle may lie outside its listed cell (device/kept.rs) */
} SphParams;

/* Two-phase model (numerics.md Part C): constants of one phase (src/physics/multiphase.rs
 * PhaseConsts, 64 bytes) and of the model (MpConsts). Passed only to the two-phase kernels. */
typedef struct PhaseConsts {
    float rho0, b, gamma, inv_gamma, cs0, mass, visco, mu;
    float colour, cohesion_a, ddt_gz, ddt_kh_cs0, visco_bound;
    float _pad[3];
} PhaseConsts;

typedef struct MpParams {
    PhaseConsts phases[4];
    float p_background; /* added to every EOS */
    float eps_over_h;   /* |grad C| > eps/h defines a normal */
    float sigma;        /* surface-tension coefficient */
    float w0;           /* W(0) */
    int harmonic;       /* 1: harmonic mean of mu */
    int nphases;
    float csf_inv_rho_mean; /* 0: CSF divided by rho_i; else 1/rho_mean (density-scaled) */
    int weighted_pressure; /* 1: density-weighted pair pressure between phases */
    int bound_phase;    /* phase of the boundary particles */
    int ddt;            /* DensityDT 0-3 */
} MpParams;

/* Wave flume (cuda/flume.cuh): moving bodies of one step (src/motion/mod.rs BodyStep) and
 * damping zones (src/physics/damping.rs DampingZone), passed by value. */
#define MAX_BODIES 8
typedef struct BodySteps {
    double delta[MAX_BODIES][3]; /* displacement of this step */
    float vel[MAX_BODIES][3];    /* imposed velocity at the new time */
    unsigned int begin[MAX_BODIES], end[MAX_BODIES]; /* id range of each body */
    int n;
    int _pad;
} BodySteps;

#define MAX_ZONES 4
typedef struct DampingZones {
    double limitmin[MAX_ZONES][3];
    double normal[MAX_ZONES][3];
    double length[MAX_ZONES], overlimit[MAX_ZONES], redumax[MAX_ZONES];
    double factor[MAX_ZONES][3];
    int n;
    int _pad;
} DampingZones;

#endif

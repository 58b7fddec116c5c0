// The CUDA language as host C++, for the kernel emulator (cuda/emu/driver.cpp): cuda/sph.cu
// compiles with g++ after this header, each CUDA thread becomes a fiber of one host thread,
// and warp collectives and __syncthreads are met by the fibers of the warp or block
// (driver.cpp). What differs from a GPU: floating-point contraction and the libm of powf and
// friends (ulps), and the order of atomics, which the kernels already make irrelevant.
#pragma once
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstring>

#define SPHYRNA_EMU 1
#define __global__
#define __device__
#define __host__
#define __forceinline__ inline
#define __launch_bounds__(...)
// Blocks run one at a time on a host thread, so a function's static is its block's shared
// memory.
#define __shared__ static thread_local

struct dim3 {
    unsigned x = 1, y = 1, z = 1;
};
extern thread_local dim3 threadIdx, blockIdx, blockDim, gridDim;

struct float2 { float x, y; };
struct float4 { float x, y, z, w; };
inline float2 make_float2(float x, float y) { return {x, y}; }
inline float4 make_float4(float x, float y, float z, float w) { return {x, y, z, w}; }

template <class T> inline T min(T a, T b) { return b < a ? b : a; }
template <class T> inline T max(T a, T b) { return a < b ? b : a; }

template <class T> inline T __ldg(const T* p) { return *p; }
template <class To, class From> inline To emu_bits(From v) {
    static_assert(sizeof(To) == sizeof(From));
    To t;
    std::memcpy(&t, &v, sizeof t);
    return t;
}
inline unsigned __float_as_uint(float v) { return emu_bits<unsigned>(v); }
inline float __uint_as_float(unsigned v) { return emu_bits<float>(v); }
inline long long __double_as_longlong(double v) { return emu_bits<long long>(v); }

// Approximations of the special-function unit (cuda/sph.cu's asm), to float rounding.
inline float emu_approx_rsqrt(float x) { return 1.f / std::sqrt(x); }
inline float emu_approx_rcp(float x) { return 1.f / x; }

// Warp collectives and the block barrier (driver.cpp): the calling fiber waits until every
// running lane of its warp (every running thread of its block) has arrived.
// EMU_ANY is __any_sync(__activemask(), ...): it completes among the lanes that wait on it
// once every running lane of the warp waits on some collective (lanes waiting elsewhere are
// not active at the vote); the others complete only when every running lane waits on them.
enum EmuOp { EMU_SHFL_DOWN, EMU_SHFL_UP, EMU_REDUCE_MIN, EMU_REDUCE_MAX, EMU_ANY, EMU_BALLOT };
uint64_t emu_warp_op(EmuOp op, uint64_t bits, unsigned arg);
void emu_syncthreads();
inline void __syncthreads() { emu_syncthreads(); }

template <class T> inline T emu_shfl(EmuOp op, T v, unsigned o) {
    uint64_t b = 0;
    std::memcpy(&b, &v, sizeof v);
    b = emu_warp_op(op, b, o);
    T r;
    std::memcpy(&r, &b, sizeof r);
    return r;
}
template <class T> inline T __shfl_down_sync(unsigned, T v, unsigned o) { return emu_shfl(EMU_SHFL_DOWN, v, o); }
template <class T> inline T __shfl_up_sync(unsigned, T v, unsigned o) { return emu_shfl(EMU_SHFL_UP, v, o); }
inline int __reduce_min_sync(unsigned, int v) { return (int)(int64_t)emu_warp_op(EMU_REDUCE_MIN, (uint64_t)(int64_t)v, 0); }
inline int __reduce_max_sync(unsigned, int v) { return (int)(int64_t)emu_warp_op(EMU_REDUCE_MAX, (uint64_t)(int64_t)v, 0); }
// The mask is the voting lanes themselves (see EMU_ANY): __activemask is its only use.
inline unsigned __activemask() { return 0xffffffffu; }
inline int __any_sync(unsigned, int pred) { return emu_warp_op(EMU_ANY, pred != 0, 0) != 0; }
// Bit l set for each lane l of the warp whose pred is true; all running lanes take part.
inline unsigned __ballot_sync(unsigned, int pred) { return (unsigned)emu_warp_op(EMU_BALLOT, pred != 0, 0); }
inline int __popc(unsigned v) { return __builtin_popcount(v); }

// Atomics, relaxed (the kernels order nothing by them).
template <class T> inline T atomicAdd(T* p, T v) { return std::atomic_ref<T>(*p).fetch_add(v, std::memory_order_relaxed); }
template <class T> inline T atomicMin(T* p, T v) {
    std::atomic_ref<T> a(*p);
    T o = a.load(std::memory_order_relaxed);
    while (v < o && !a.compare_exchange_weak(o, v, std::memory_order_relaxed)) {}
    return o;
}
template <class T> inline T atomicMax(T* p, T v) {
    std::atomic_ref<T> a(*p);
    T o = a.load(std::memory_order_relaxed);
    while (o < v && !a.compare_exchange_weak(o, v, std::memory_order_relaxed)) {}
    return o;
}

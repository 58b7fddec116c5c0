// A CUDA driver for machines without a GPU: libcuda.so with the part of the driver API that
// cudarc calls for sphyrna, running the kernels of cuda/sph.cu compiled for the host. Built
// and used by scripts/emu-gpu.sh (tests/gpu_emulated.rs in CI): the binary's GPU path, host
// code and kernels, then runs unchanged, so that CI compares it with the CPU path (gpu-check).
//
// Device memory is host memory (a device pointer is a host address); every call is
// synchronous, so streams and events only order what is already in order. A launch runs its
// blocks on the host's cores ($SPHYRNA_EMU_THREADS), each block on one core; each CUDA
// thread of a block is a fiber, run until it finishes or meets a warp collective or
// __syncthreads, which complete when every running lane of the warp (thread of the block)
// has arrived. cuModuleGetFunction finds kernels by name in the table of the host build
// (kernels.inc, generated from cuda/sph.cu), not in the PTX.
#include "cuda_host.h"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

#include "../sph.cu"

thread_local dim3 threadIdx, blockIdx, blockDim, gridDim;

// ---------------------------------------------------------------- fibers
extern "C" void emu_switch(void** save_sp, void* load_sp);
#if defined(__x86_64__)
// Saves the callee-saved registers of the System V ABI on the current stack, stores the
// stack pointer in *save_sp, and resumes the fiber whose stack pointer is load_sp.
asm(R"(
.text
.globl emu_switch
.type emu_switch,@function
emu_switch:
    pushq %rbp
    pushq %rbx
    pushq %r12
    pushq %r13
    pushq %r14
    pushq %r15
    movq %rsp, (%rdi)
    movq %rsi, %rsp
    popq %r15
    popq %r14
    popq %r13
    popq %r12
    popq %rbx
    popq %rbp
    ret
.size emu_switch,.-emu_switch
)");
constexpr int SAVED_REGS = 6;
#else
#error "the kernel emulator's fiber switch is written for x86-64"
#endif

namespace {

enum State { READY, WAIT_WARP, WAIT_BLOCK, DONE };

struct Fiber {
    void* sp = nullptr;
    State state = READY;
    EmuOp op = EMU_SHFL_DOWN;
    uint64_t val = 0, result = 0;
    unsigned arg = 0;
    dim3 tid;
};

constexpr size_t STACK_BYTES = 256 * 1024;

struct Block {
    std::vector<Fiber> fibers;
    std::vector<char*> stacks;
    void* sched_sp = nullptr;
    Fiber* current = nullptr;
    void (*launch)(void**) = nullptr;
    void** args = nullptr;
};
thread_local Block blk;

void fiber_entry() {
    blk.launch(blk.args);
    blk.current->state = DONE;
    emu_switch(&blk.current->sp, blk.sched_sp);
    __builtin_unreachable();
}

void yield(State s) {
    blk.current->state = s;
    emu_switch(&blk.current->sp, blk.sched_sp);
}

// Completes the collective of the warp of lanes [first, first + n) if every running lane
// waits on it, or the vote (EMU_ANY) of the lanes that wait on one once every running lane
// waits on some collective; returns whether it did.
bool resolve_warp(size_t first, size_t n) {
    Fiber* f = &blk.fibers[first];
    const Fiber* waiting = nullptr;
    bool vote = false;
    for (size_t l = 0; l < n; l++) {
        if (f[l].state == READY || f[l].state == WAIT_BLOCK) return false;
        if (f[l].state != WAIT_WARP) continue;
        if (!waiting) waiting = &f[l];
        vote |= f[l].op == EMU_ANY;
    }
    if (!waiting) return false;
    const EmuOp op = vote ? EMU_ANY : waiting->op;
    int64_t lo = INT64_MAX, hi = INT64_MIN;
    uint64_t any = 0;
    for (size_t l = 0; l < n; l++) {
        if (f[l].state != WAIT_WARP || (vote && f[l].op != EMU_ANY)) continue;
        if (f[l].op != op) {
            std::fprintf(stderr, "kernel emulator: lanes of one warp wait on different collectives\n");
            std::abort();
        }
        lo = std::min(lo, (int64_t)f[l].val);
        hi = std::max(hi, (int64_t)f[l].val);
        any |= f[l].val;
    }
    const auto in_op = [&](size_t l) { return f[l].state == WAIT_WARP && f[l].op == op; };
    uint64_t ballot = 0;
    for (size_t l = 0; l < n; l++)
        if (in_op(l) && f[l].val != 0) ballot |= uint64_t{1} << l;
    for (size_t l = 0; l < n; l++) {
        if (!in_op(l)) continue;
        const size_t o = f[l].arg;
        switch (op) {
            case EMU_SHFL_DOWN: f[l].result = l + o < n && in_op(l + o) ? f[l + o].val : f[l].val; break;
            case EMU_SHFL_UP: f[l].result = l >= o && in_op(l - o) ? f[l - o].val : f[l].val; break;
            case EMU_REDUCE_MIN: f[l].result = (uint64_t)lo; break;
            case EMU_REDUCE_MAX: f[l].result = (uint64_t)hi; break;
            case EMU_ANY: f[l].result = any != 0; break;
            case EMU_BALLOT: f[l].result = ballot; break;
        }
    }
    for (size_t l = 0; l < n; l++)
        if (in_op(l)) f[l].state = READY;
    return true;
}

// SPHYRNA_EMU_ORDER=reverse runs the threads of a block last to first between collectives:
// a kernel whose result depends on that order (a missing __syncthreads, lanes of a warp
// assumed in step without a collective) then gives other results.
bool reverse_order() {
    static const bool r = [] {
        const char* e = std::getenv("SPHYRNA_EMU_ORDER");
        return e && std::strcmp(e, "reverse") == 0;
    }();
    return r;
}

// Runs one block of the current launch to its end.
void run_block() {
    const size_t n = (size_t)blockDim.x * blockDim.y * blockDim.z;
    while (blk.stacks.size() < n) blk.stacks.push_back(static_cast<char*>(std::malloc(STACK_BYTES)));
    blk.fibers.assign(n, Fiber{});
    for (size_t t = 0; t < n; t++) {
        Fiber& f = blk.fibers[t];
        f.tid = {unsigned(t % blockDim.x), unsigned(t / blockDim.x % blockDim.y), unsigned(t / (blockDim.x * blockDim.y))};
        auto top = reinterpret_cast<uintptr_t>(blk.stacks[t] + STACK_BYTES) & ~uintptr_t(15);
        void** sp = reinterpret_cast<void**>(top);
        *--sp = nullptr;  // the return address fiber_entry never uses (keeps the ABI's alignment)
        *--sp = reinterpret_cast<void*>(&fiber_entry);
        for (int r = 0; r < SAVED_REGS; r++) *--sp = nullptr;
        f.sp = sp;
    }
    size_t done = 0;
    while (done < n) {
        for (size_t k = 0; k < n; k++) {
            Fiber& f = blk.fibers[reverse_order() ? n - 1 - k : k];
            if (f.state != READY) continue;
            blk.current = &f;
            threadIdx = f.tid;
            emu_switch(&blk.sched_sp, f.sp);
            if (f.state == DONE) done++;
        }
        if (done == n) break;
        bool moved = false;
        for (size_t w = 0; w < n; w += 32) moved |= resolve_warp(w, std::min<size_t>(32, n - w));
        if (moved) continue;
        size_t waiting = 0;
        for (const Fiber& f : blk.fibers) waiting += f.state == WAIT_BLOCK;
        if (waiting + done == n) {
            for (Fiber& f : blk.fibers)
                if (f.state == WAIT_BLOCK) f.state = READY;
            continue;
        }
        std::fprintf(stderr, "kernel emulator: deadlock (threads wait on collectives that cannot complete)\n");
        std::abort();
    }
}

template <class... A, size_t... I>
void call_with(void (*k)(A...), void** a, std::index_sequence<I...>) {
    k(*static_cast<std::remove_cv_t<A>*>(a[I])...);
}
template <class... A> void call_kernel(void (*k)(A...), void** a) { call_with(k, a, std::index_sequence_for<A...>{}); }

struct Entry {
    const char* name;
    void (*launch)(void**);
};
#define EMU_KERNEL(n) {#n, [](void** a) { call_kernel(n, a); }},
const Entry KERNELS[] = {
#include "kernels.inc"
};

}  // namespace

uint64_t emu_warp_op(EmuOp op, uint64_t bits, unsigned arg) {
    Fiber* f = blk.current;
    f->op = op;
    f->val = bits;
    f->arg = arg;
    yield(WAIT_WARP);
    return f->result;
}
void emu_syncthreads() { yield(WAIT_BLOCK); }

// ---------------------------------------------------------------- driver API
extern "C" {
typedef int CUresult;
typedef int CUdevice;
typedef unsigned long long CUdeviceptr;
enum {
    CUDA_SUCCESS = 0,
    CUDA_ERROR_INVALID_VALUE = 1,
    CUDA_ERROR_OUT_OF_MEMORY = 2,
    CUDA_ERROR_INVALID_DEVICE = 101,
    CUDA_ERROR_NOT_FOUND = 500,
};
constexpr size_t EMU_MEMORY = size_t(8) << 30;
static int g_ctx = 0;
static std::atomic<size_t> g_used{0};
// Host threads that run the blocks of a launch (blocks are independent: they meet only in
// atomics): $SPHYRNA_EMU_THREADS, else the machine's cores; they live as long as the process.
class Pool {
  public:
    Pool() {
        const char* e = std::getenv("SPHYRNA_EMU_THREADS");
        const long v = e ? std::atol(e) : 0;
        const size_t n = v > 0 ? size_t(v) : std::max<size_t>(1, std::thread::hardware_concurrency());
        for (size_t w = 1; w < n; w++) std::thread([this] { serve(); }).detach();
        helpers_ = n - 1;
    }
    // Runs job on this thread and, if wide, on every helper too; returns when all are done.
    void run(bool wide, const std::function<void()>& job) {
        if (!wide || helpers_ == 0) return job();
        {
            std::lock_guard<std::mutex> l(m_);
            job_ = &job;
            busy_ = helpers_;
            gen_++;
        }
        cv_.notify_all();
        job();
        std::unique_lock<std::mutex> l(m_);
        done_.wait(l, [this] { return busy_ == 0; });
    }

  private:
    void serve() {
        uint64_t seen = 0;
        for (;;) {
            const std::function<void()>* job;
            {
                std::unique_lock<std::mutex> l(m_);
                cv_.wait(l, [&] { return gen_ != seen; });
                seen = gen_;
                job = job_;
            }
            (*job)();
            std::lock_guard<std::mutex> l(m_);
            if (--busy_ == 0) done_.notify_one();
        }
    }
    std::mutex m_;
    std::condition_variable cv_, done_;
    const std::function<void()>* job_ = nullptr;
    uint64_t gen_ = 0;
    size_t busy_ = 0, helpers_ = 0;
};
static Pool& pool() {
    static Pool* p = new Pool;  // never destroyed: its threads outlive main's statics
    return *p;
}

#define API __attribute__((visibility("default"))) CUresult

API cuInit(unsigned) { return CUDA_SUCCESS; }
API cuDriverGetVersion(int* v) { *v = 13000; return CUDA_SUCCESS; }
API cuDeviceGetCount(int* n) { *n = 1; return CUDA_SUCCESS; }
API cuDeviceGet(CUdevice* d, int ordinal) {
    if (ordinal != 0) return CUDA_ERROR_INVALID_DEVICE;
    *d = 0;
    return CUDA_SUCCESS;
}
API cuDeviceGetName(char* name, int len, CUdevice) {
    std::snprintf(name, len, "sphyrna kernel emulator (host CPU)");
    return CUDA_SUCCESS;
}
API cuDeviceGetAttribute(int* v, int attrib, CUdevice) {
    switch (attrib) {
        case 1: *v = 1024; break;           // max threads per block
        case 10: *v = 32; break;            // warp size
        case 16: *v = 1; break;             // multiprocessors
        case 75: *v = 9; break;             // compute capability major
        case 76: *v = 0; break;             // minor
        case 115: *v = 0; break;            // memory pools: no (cuMemAlloc)
        default: *v = 0; break;
    }
    return CUDA_SUCCESS;
}
API cuDeviceTotalMem_v2(size_t* b, CUdevice) { *b = EMU_MEMORY; return CUDA_SUCCESS; }
API cuDevicePrimaryCtxRetain(void** c, CUdevice) { *c = &g_ctx; return CUDA_SUCCESS; }
API cuDevicePrimaryCtxRelease_v2(CUdevice) { return CUDA_SUCCESS; }
API cuDevicePrimaryCtxRelease(CUdevice) { return CUDA_SUCCESS; }
API cuCtxSetCurrent(void*) { return CUDA_SUCCESS; }
API cuCtxGetCurrent(void** c) { *c = &g_ctx; return CUDA_SUCCESS; }
API cuCtxPushCurrent_v2(void*) { return CUDA_SUCCESS; }
API cuCtxPopCurrent_v2(void** c) { if (c) *c = &g_ctx; return CUDA_SUCCESS; }
API cuCtxGetDevice(CUdevice* d) { *d = 0; return CUDA_SUCCESS; }
API cuCtxSynchronize() { return CUDA_SUCCESS; }
API cuMemGetInfo_v2(size_t* free, size_t* total) {
    *total = EMU_MEMORY;
    *free = EMU_MEMORY - std::min(g_used.load(), EMU_MEMORY);
    return CUDA_SUCCESS;
}
API cuMemAlloc_v2(CUdeviceptr* p, size_t bytes) {
    // Twice 256 bytes more: the size in front, and CUDA's alignment.
    char* raw = static_cast<char*>(std::aligned_alloc(256, (bytes + 511) / 256 * 256 + 256));
    if (!raw) return CUDA_ERROR_OUT_OF_MEMORY;
    *reinterpret_cast<size_t*>(raw) = bytes;
    g_used += bytes;
    *p = reinterpret_cast<CUdeviceptr>(raw + 256);
    return CUDA_SUCCESS;
}
API cuMemFree_v2(CUdeviceptr p) {
    if (!p) return CUDA_SUCCESS;
    char* raw = reinterpret_cast<char*>(p) - 256;
    g_used -= *reinterpret_cast<size_t*>(raw);
    std::free(raw);
    return CUDA_SUCCESS;
}
API cuMemAllocAsync(CUdeviceptr* p, size_t bytes, void*) { return cuMemAlloc_v2(p, bytes); }
API cuMemFreeAsync(CUdeviceptr p, void*) { return cuMemFree_v2(p); }
API cuMemcpyHtoD_v2(CUdeviceptr d, const void* h, size_t n) { std::memcpy(reinterpret_cast<void*>(d), h, n); return CUDA_SUCCESS; }
API cuMemcpyDtoH_v2(void* h, CUdeviceptr d, size_t n) { std::memcpy(h, reinterpret_cast<void*>(d), n); return CUDA_SUCCESS; }
API cuMemcpyDtoD_v2(CUdeviceptr d, CUdeviceptr s, size_t n) {
    std::memmove(reinterpret_cast<void*>(d), reinterpret_cast<void*>(s), n);
    return CUDA_SUCCESS;
}
API cuMemcpyHtoDAsync_v2(CUdeviceptr d, const void* h, size_t n, void*) { return cuMemcpyHtoD_v2(d, h, n); }
API cuMemcpyDtoHAsync_v2(void* h, CUdeviceptr d, size_t n, void*) { return cuMemcpyDtoH_v2(h, d, n); }
API cuMemcpyDtoDAsync_v2(CUdeviceptr d, CUdeviceptr s, size_t n, void*) { return cuMemcpyDtoD_v2(d, s, n); }
API cuMemsetD8_v2(CUdeviceptr d, unsigned char v, size_t n) { std::memset(reinterpret_cast<void*>(d), v, n); return CUDA_SUCCESS; }
API cuMemsetD8Async(CUdeviceptr d, unsigned char v, size_t n, void*) { return cuMemsetD8_v2(d, v, n); }
API cuMemsetD32Async(CUdeviceptr d, unsigned v, size_t n, void*) {
    std::fill_n(reinterpret_cast<unsigned*>(d), n, v);
    return CUDA_SUCCESS;
}
API cuStreamCreate(void** s, unsigned) { *s = &g_ctx; return CUDA_SUCCESS; }
API cuStreamDestroy_v2(void*) { return CUDA_SUCCESS; }
API cuStreamSynchronize(void*) { return CUDA_SUCCESS; }
API cuStreamQuery(void*) { return CUDA_SUCCESS; }
API cuStreamWaitEvent(void*, void*, unsigned) { return CUDA_SUCCESS; }
// An event is the wall time of its recording (all work before it is done by then).
API cuEventCreate(void** e, unsigned) { *e = new double(0.0); return CUDA_SUCCESS; }
API cuEventDestroy_v2(void* e) { delete static_cast<double*>(e); return CUDA_SUCCESS; }
API cuEventRecord(void* e, void*) {
    using namespace std::chrono;
    *static_cast<double*>(e) = duration<double>(steady_clock::now().time_since_epoch()).count();
    return CUDA_SUCCESS;
}
API cuEventRecordWithFlags(void* e, void* s, unsigned) { return cuEventRecord(e, s); }
API cuEventSynchronize(void*) { return CUDA_SUCCESS; }
API cuEventQuery(void*) { return CUDA_SUCCESS; }
API cuEventElapsedTime(float* ms, void* a, void* b) {
    *ms = float((*static_cast<double*>(b) - *static_cast<double*>(a)) * 1e3);
    return CUDA_SUCCESS;
}
API cuEventElapsedTime_v2(float* ms, void* a, void* b) { return cuEventElapsedTime(ms, a, b); }
API cuModuleLoadData(void** m, const void*) { *m = &g_ctx; return CUDA_SUCCESS; }
API cuModuleUnload(void*) { return CUDA_SUCCESS; }
API cuModuleGetFunction(void** f, void*, const char* name) {
    for (const Entry& e : KERNELS)
        if (std::strcmp(e.name, name) == 0) {
            *f = const_cast<Entry*>(&e);
            return CUDA_SUCCESS;
        }
    return CUDA_ERROR_NOT_FOUND;
}
API cuFuncGetAttribute(int* v, int, void*) { *v = 0; return CUDA_SUCCESS; }
API cuFuncSetAttribute(void*, int, int) { return CUDA_SUCCESS; }
API cuLaunchKernel(void* f, unsigned gx, unsigned gy, unsigned gz, unsigned bx, unsigned by, unsigned bz, unsigned,
                   void*, void** params, void**) {
    if (!f || bx * by * bz == 0 || bx * by * bz > 1024) return CUDA_ERROR_INVALID_VALUE;
    const dim3 grid{gx, gy, gz}, block{bx, by, bz};
    const size_t nblocks = size_t(gx) * gy * gz;
    std::atomic<size_t> next{0};
    pool().run(nblocks >= 8, [&] {
        blk.launch = static_cast<Entry*>(f)->launch;
        blk.args = params;
        gridDim = grid;
        blockDim = block;
        for (size_t b; (b = next.fetch_add(1)) < nblocks;) {
            blockIdx = {unsigned(b % gx), unsigned(b / gx % gy), unsigned(b / (size_t(gx) * gy))};
            run_block();
        }
    });
    return CUDA_SUCCESS;
}
API cuGetErrorString(CUresult e, const char** s) {
    *s = e == CUDA_SUCCESS ? "no error" : "kernel emulator error";
    return CUDA_SUCCESS;
}
API cuGetErrorName(CUresult e, const char** s) {
    *s = e == CUDA_SUCCESS ? "CUDA_SUCCESS" : "CUDA_ERROR_EMULATOR";
    return CUDA_SUCCESS;
}
}

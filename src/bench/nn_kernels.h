// Kernel micro-benchmark of the nn hot path on the paper's shapes (T tasks × rows, K sets,
// 3×400 hidden, actor 39→…→8, critic 43→…→1): GFLOP/s of compose, forward, backward (dX, dΦ/dw),
// Adam, plus a plain sgemm probe of the same GEMM shapes (what the layer code should approach).
#pragma once
#include <string>
#include <vector>

namespace nn {

struct BenchShapes {
  int T = 10, rows = 128, K = 5, hidden = 400, layers = 3;
  int actor_in = 39, actor_out = 8, critic_in = 43, critic_out = 1;
};

struct KernelResult {
  std::string name;  // e.g. "critic forward"
  double flop = 0;  // FLOPs per call (GEMM 2·M·N·K, or elementwise ops for memory-bound kernels)
  double ms = 0;    // median ms per call
  double ms_best = 0;      // fastest call (the kernel's speed on a busy machine)
  double gflops = 0;       // flop / ms / 1e6
  double gflops_best = 0;  // flop / ms_best / 1e6
  double gbytes_s = 0;     // memory-bound kernels: bytes moved per second (0 if not meaningful)
};

// time each kernel `reps` times (median) with the current OpenMP thread count
std::vector<KernelResult> bench_kernels(const BenchShapes& s = {}, int reps = 20);

// sgemm probe: the forward+backward GEMMs of one actor and one critic pass on these shapes, as
// bare per-task cblas_sgemm calls (OpenMP over tasks); returns GFLOP/s (median of reps)
double sgemm_probe_gflops(const BenchShapes& s = {}, int reps = 20);

// the machine's FMA peak with the current OpenMP thread count: every thread runs 12 independent
// chains of vector FMAs of the build's widest kind (simd::V) from registers, no memory traffic;
// GFLOP/s (2 per lane per FMA), best of reps. No GEMM can beat it: achieved / peak says how much
// of the machine the update uses, comparable across machines of different speed.
double fma_peak_gflops(int reps = 5);

// the same on one thread per CPU second the thread ran (CLOCK_THREAD_CPUTIME_ID): what a core
// does while it runs, which a loaded machine's preemptions do not lower
double fma_peak_gflops_per_cpu_second(int reps = 5);

// the same for the bf16 dot product (vdpbf16ps: 2 multiply-adds per fp32 lane, 4 FLOPs), the
// bound on the bf16 GEMMs; 0 where the build has no AVX-512 BF16
double bf16_dot_peak_gflops(int reps = 5);

// one 128-row GEMM of each layer shape (39→400, 43→400, 400→400, 400→8, 400→1) as forward
// (X W), dX (dY Wᵀ) and dW (Xᵀ dY), single-threaded, with the given backend: GFLOP/s rows named
// "<in>x<out> fwd|dX|dW"
std::vector<KernelResult> bench_gemm_shapes(int rows = 128, int reps = 50);

// print results as a table to stdout
void print_kernel_results(const std::vector<KernelResult>& r);

}  // namespace nn

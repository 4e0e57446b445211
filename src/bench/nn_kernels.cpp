// Kernel micro-benchmark on the paper's shapes and the bare-sgemm probe.
#include "bench/nn_kernels.h"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <functional>

#include "util/clock.h"
#include "nn/adam.h"
#include "nn/gemm.h"
#include "nn/mlp.h"
#include "nn/simd.h"
#include "util/rng.h"

namespace nn {

namespace {

// median milliseconds of reps calls (after one warm-up call)
struct Timing {
  double median = 0, best = 0;  // ms
};

// median and best milliseconds of reps calls (after one warm-up call)
Timing time_ms(const std::function<void()>& f, int reps) {
  f();
  std::vector<double> ms;
  for (int i = 0; i < reps; ++i) {
    auto t0 = std::chrono::steady_clock::now();
    f();
    auto t1 = std::chrono::steady_clock::now();
    ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  return {ms[ms.size() / 2], ms[0]};
}

KernelResult result(const std::string& name, double flop, Timing t, double bytes = 0) {
  const double ms = t.median;
  KernelResult r;
  r.name = name;
  r.flop = flop;
  r.ms = ms;
  r.gflops = flop / ms / 1e6;
  r.ms_best = t.best;
  r.gflops_best = flop / t.best / 1e6;
  r.gbytes_s = bytes > 0 ? bytes / ms / 1e6 : 0;
  return r;
}

MlpConfig net_config(const BenchShapes& s, int in, int out, LayerKind kind) {
  MlpConfig c;
  c.dims.push_back(in);
  for (int l = 0; l < s.layers; ++l) c.dims.push_back(s.hidden);
  c.dims.push_back(out);
  c.kinds.assign(c.dims.size() - 1, kind);
  c.K = s.K;
  c.T = s.T;
  c.max_rows = s.T * s.rows;
  return c;
}

void fill(util::Rng& rng, std::vector<float>& v, float scale) {
  for (auto& x : v) x = (float)(scale * rng.normal());
}

}  // namespace

std::vector<KernelResult> bench_kernels(const BenchShapes& s, int reps) {
  gemm_setup();
  util::Rng rng = util::Rng::stream(1, "bench_kernels");
  const int N = s.T * s.rows;
  std::vector<int> offset(s.T + 1);
  for (int t = 0; t <= s.T; ++t) offset[t] = t * s.rows;
  std::vector<float> w((size_t)s.T * s.K), dw(w.size());
  fill(rng, w, 1.f);
  std::vector<KernelResult> out;

  // compositional actor and critic, and a shared (MT-SAC) critic for comparison
  struct Net {
    const char* name;
    int in, out;
    LayerKind kind;
  };
  const Net nets[] = {{"actor", s.actor_in, s.actor_out, LayerKind::compositional},
                      {"critic", s.critic_in, s.critic_out, LayerKind::compositional},
                      {"mtsac-critic", s.critic_in + s.T, s.critic_out, LayerKind::shared}};
  size_t total_params = 0;
  for (const Net& nd : nets) {
    Mlp net(net_config(s, nd.in, nd.out, nd.kind));
    util::Rng r2 = util::Rng::stream(2, "bench_kernels_init");
    std::vector<InitSpec> ws(net.num_layers(), {InitKind::uniform_fan_in, 0}),
        bs(net.num_layers(), {InitKind::zeros, 0});
    net.init(r2, ws, bs, true);
    std::vector<float> x((size_t)N * nd.in), dy((size_t)N * nd.out), dx(x.size());
    fill(rng, x, 1.f);
    fill(rng, dy, 1.f);
    const std::string n = nd.name;
    if (nd.kind == LayerKind::compositional) total_params += net.num_params();
    // compose: reads K sets, writes T composed copies
    double elems = 0;
    for (int l = 0; l < net.num_layers(); ++l)
      elems += (double)net.layer_shape(l).in * net.layer_shape(l).out;
    if (net.uses_w()) {
      const double flop = 2.0 * s.T * s.K * elems, bytes = 4.0 * (s.K + s.T) * elems;
      out.push_back(
          result(n + " compose", flop, time_ms([&] { net.compose(w.data()); }, reps), bytes));
    }
    net.compose(w.data());
    out.push_back(result(n + " forward", net.forward_flops(N),
                         time_ms([&] { net.forward(offset.data(), x.data()); }, reps)));
    MlpGrads gdx;  // actor step through a critic: dX only
    gdx.params = false;
    gdx.dx = dx.data();
    out.push_back(result(
        n + " backward dX only", net.backward_flops(N, false, true),
        time_ms([&] { net.backward(offset.data(), x.data(), dy.data(), w.data(), gdx); }, reps)));
    MlpGrads gp;  // critic step: weight grads (+ dw), no input grad
    out.push_back(result(
        n + " backward dW (no dw)", net.backward_flops(N, true, false),
        time_ms([&] { net.backward(offset.data(), x.data(), dy.data(), w.data(), gp); }, reps)));
    if (net.uses_w()) {
      gp.dw = dw.data();
      const double mixbytes = 4.0 * (2 * s.K + s.T) * elems;
      out.push_back(result(
          n + " backward dW + dw", net.backward_flops(N, true, false),
          time_ms([&] { net.backward(offset.data(), x.data(), dy.data(), w.data(), gp); }, reps),
          mixbytes));
    }
  }
  // Adam over the actor + two critics' parameters
  {
    // total_params holds the actor and one critic: add the second critic
    Mlp critic(net_config(s, s.critic_in, s.critic_out, LayerKind::compositional));
    const size_t all = total_params + critic.num_params();
    std::vector<float> p(all, 0.1f), g(all, 0.01f);
    Adam adam(all, AdamConfig{});
    out.push_back(result("adam (actor + 2 critics)", 12.0 * all,
                         time_ms([&] { adam.step(p.data(), g.data()); }, reps), 28.0 * all));
  }
  // every nn kernel of one PaCo-SAC update in the order of the agent (no losses, no Polyak):
  // compose all, actor(s'), 2 targets, 2 critics fwd+bwd(dW, dw)+Adam, actor(s), recompose and
  // forward 2 critics, their dX (action columns), actor bwd(dW, dw)+Adam
  {
    Mlp actor(net_config(s, s.actor_in, s.actor_out, LayerKind::compositional));
    Mlp critic[2] = {Mlp(net_config(s, s.critic_in, s.critic_out, LayerKind::compositional)),
                     Mlp(net_config(s, s.critic_in, s.critic_out, LayerKind::compositional))};
    Mlp target[2] = {critic[0], critic[1]};
    util::Rng r2 = util::Rng::stream(4, "bench_update_init");
    for (Mlp* m : {&actor, &critic[0], &critic[1], &target[0], &target[1]})
      for (size_t i = 0; i < m->num_params(); ++i) m->params()[i] = (float)(0.03 * r2.normal());
    Adam aopt(actor.num_params(), AdamConfig{}),
        copt[2] = {Adam(critic[0].num_params(), {}), Adam(critic[1].num_params(), {})};
    std::vector<float> xa((size_t)N * s.actor_in), xc((size_t)N * s.critic_in),
        dq((size_t)N * s.critic_out), dxa((size_t)N * (s.critic_in - s.actor_in)),
        dhead((size_t)N * s.actor_out);
    fill(rng, xa, 1.f);
    fill(rng, xc, 1.f);
    fill(rng, dq, 1e-3f);
    fill(rng, dhead, 1e-3f);
    auto update = [&] {
      actor.compose(w.data());
      for (int i = 0; i < 2; ++i) critic[i].compose(w.data()), target[i].compose(w.data());
      actor.forward(offset.data(), xa.data());
      for (int i = 0; i < 2; ++i) target[i].forward(offset.data(), xc.data());
      for (int i = 0; i < 2; ++i) {
        critic[i].forward(offset.data(), xc.data());
        MlpGrads g;
        g.dw = dw.data();
        critic[i].backward(offset.data(), xc.data(), dq.data(), w.data(), g);
        copt[i].step(critic[i].params(), critic[i].grads());
      }
      actor.forward(offset.data(), xa.data());
      for (int i = 0; i < 2; ++i) {
        critic[i].compose(w.data());
        critic[i].forward(offset.data(), xc.data());
        MlpGrads g;
        g.params = false;
        g.dx = dxa.data();
        g.dx_col0 = s.actor_in;
        critic[i].backward(offset.data(), xc.data(), dq.data(), w.data(), g);
      }
      MlpGrads g;
      g.dw = dw.data();
      actor.backward(offset.data(), xa.data(), dhead.data(), w.data(), g);
      aopt.step(actor.params(), actor.grads());
    };
    const Mlp& c0 = critic[0];
    // actor: 2 forwards + 1 backward; critics: 6 forwards (2 targets, 2 + 2 critics), 2 dW
    // backwards, 2 dX backwards
    const double flop = 2 * actor.forward_flops(N) + actor.backward_flops(N, true, false) +
                        6 * c0.forward_flops(N) + 2 * c0.backward_flops(N, true, false) +
                        2 * c0.backward_flops(N, false, true, s.actor_in);
    out.push_back(result("paco update kernels (no losses)", flop, time_ms(update, reps)));
  }
  return out;
}

double fma_peak_gflops(int reps) {
  using namespace simd;
  constexpr int kChains = 12;  // > FMA latency x FMA ports (4 x 2 on Zen 4/5, Intel cores)
  const long iters = 4000000;  // x 12 chains x 2·kLanes flops: ~6 ms a thread at 200 GFLOP/s
  double best = 0;
  for (int r = 0; r < reps; ++r) {
    float sink = 0;
    int threads = 1;
    const double t0 = omp_get_wtime();
#pragma omp parallel reduction(+ : sink)
    {
#pragma omp master
      threads = omp_get_num_threads();
      // a ← a·x + y stays finite and normal: x just above 1, y just below
      V acc[kChains];
      const V x = bcast(1.0000001f), y = bcast(0.9999999f);
      for (int c = 0; c < kChains; ++c) acc[c] = bcast((float)c);
      for (long i = 0; i < iters; ++i)
        for (int c = 0; c < kChains; ++c) acc[c] = fmadd(acc[c], x, y);
      V s = acc[0];
      for (int c = 1; c < kChains; ++c) s = add(s, acc[c]);
      sink += hsum(s);
    }
    const double dt = omp_get_wtime() - t0;
    // the sum is used, so the chains are not optimised away
    if (sink == 0.123f) std::printf(" ");
    const double gflops = threads * (double)iters * kChains * 2.0 * kLanes / dt / 1e9;
    best = std::max(best, gflops);
  }
  return best;
}

double fma_peak_gflops_per_cpu_second(int reps) {
  using namespace simd;
  constexpr int kChains = 12;  // as fma_peak_gflops
  const long iters = 4000000;
  double best = 0;
  for (int r = 0; r < reps; ++r) {
    V acc[kChains];
    const V x = bcast(1.0000001f), y = bcast(0.9999999f);
    for (int c = 0; c < kChains; ++c) acc[c] = bcast((float)c);
    const double t0 = util::thread_cpu_seconds();
    for (long i = 0; i < iters; ++i)
      for (int c = 0; c < kChains; ++c) acc[c] = fmadd(acc[c], x, y);
    const double dt = util::thread_cpu_seconds() - t0;
    V s = acc[0];
    for (int c = 1; c < kChains; ++c) s = add(s, acc[c]);
    if (hsum(s) == 0.123f) std::printf(" ");  // the chains are used
    best = std::max(best, (double)iters * kChains * 2.0 * kLanes / dt / 1e9);
  }
  return best;
}

double bf16_dot_peak_gflops(int reps) {
#if defined(__AVX512BF16__) && defined(__AVX512BW__)
  constexpr int kChains = 12;
  const long iters = 4000000;
  double best = 0;
  for (int r = 0; r < reps; ++r) {
    float sink = 0;
    int threads = 1;
    const double t0 = omp_get_wtime();
#pragma omp parallel reduction(+ : sink)
    {
#pragma omp master
      threads = omp_get_num_threads();
      // a ← a + x₀y₀ + x₁y₁ with tiny products: stays finite; x, y opaque to the compiler
      __m512 acc[kChains];
      volatile float xv = 1e-20f;
      const __m512bh x = _mm512_cvtne2ps_pbh(_mm512_set1_ps(xv), _mm512_set1_ps(xv));
      const __m512bh y = _mm512_cvtne2ps_pbh(_mm512_set1_ps(1.f), _mm512_set1_ps(1.f));
      for (int c = 0; c < kChains; ++c) acc[c] = _mm512_set1_ps((float)c);
      for (long i = 0; i < iters; ++i)
        for (int c = 0; c < kChains; ++c) acc[c] = _mm512_dpbf16_ps(acc[c], x, y);
      __m512 s = acc[0];
      for (int c = 1; c < kChains; ++c) s = _mm512_add_ps(s, acc[c]);
      sink += simd::hsum(simd::V{s});
    }
    const double dt = omp_get_wtime() - t0;
    if (sink == 0.123f) std::printf(" ");
    best = std::max(best, threads * (double)iters * kChains * 4.0 * 16 / dt / 1e9);
  }
  return best;
#else
  (void)reps;
  return 0;
#endif
}

double sgemm_probe_gflops(const BenchShapes& s, int reps) {
  gemm_setup();
  util::Rng rng = util::Rng::stream(3, "sgemm_probe");
  const int R = s.rows, T = s.T, H = s.hidden;
  // layer shapes of one actor and one critic pass
  std::vector<std::pair<int, int>> shapes;
  for (int net = 0; net < 2; ++net) {
    const int in = net == 0 ? s.actor_in : s.critic_in, out = net == 0 ? s.actor_out : s.critic_out;
    shapes.push_back({in, H});
    for (int l = 1; l < s.layers; ++l) shapes.push_back({H, H});
    shapes.push_back({H, out});
  }
  const size_t big = (size_t)std::max(H, std::max(s.actor_in, s.critic_in)) * H;
  std::vector<float> X((size_t)T * R * H), Y((size_t)T * R * H), dX(X.size()), Wt((size_t)T * big),
      dW((size_t)T * big);
  for (auto& v : X) v = (float)rng.normal();
  for (auto& v : Y) v = (float)rng.normal();
  for (auto& v : Wt) v = (float)(0.05 * rng.normal());
  double flop = 0;
  for (auto& sh : shapes) flop += 3 * 2.0 * T * R * sh.first * sh.second;
  // forward, dX and dW GEMMs of every layer, per task, OpenMP over tasks
  const double ms =
      time_ms(
          [&] {
            for (auto& sh : shapes) {
              const int in = sh.first, out = sh.second;
#pragma omp parallel for schedule(static)
              for (int t = 0; t < T; ++t) {
                const float* x = X.data() + (size_t)t * R * H;
                float* y = Y.data() + (size_t)t * R * H;
                const float* W = Wt.data() + t * big;
                sgemm(false, false, R, out, in, 1.f, x, in, W, out, 0.f, y, out);
                sgemm(false, true, R, in, out, 1.f, y, out, W, out, 0.f,
                      dX.data() + (size_t)t * R * H, in);
                sgemm(true, false, in, out, R, 1.f, x, in, y, out, 0.f, dW.data() + t * big, out);
              }
            }
          },
          reps)
          .median;
  return flop / ms / 1e6;
}

std::vector<KernelResult> bench_gemm_shapes(int R, int reps) {
  gemm_setup();
  util::Rng rng = util::Rng::stream(5, "bench_gemm_shapes");
  const int shapes[][2] = {{39, 400}, {43, 400}, {400, 400}, {400, 8}, {400, 1}};
  std::vector<float> X((size_t)R * 400), W(400 * 400), dY((size_t)R * 400), Y(dY.size()),
      dX(X.size()), dW(W.size());
  fill(rng, X, 1.f);
  fill(rng, W, 0.05f);
  fill(rng, dY, 1.f);
  std::vector<KernelResult> out;
  for (const auto& sh : shapes) {
    const int in = sh[0], o = sh[1];
    const double f = 2.0 * R * in * o;
    const std::string n = std::to_string(in) + "x" + std::to_string(o);
    // outputs go to their own buffers so the inputs never drift (no denormals)
    out.push_back(result(n + " fwd", f,
                         time_ms(
                             [&] {
                               sgemm(false, false, R, o, in, 1.f, X.data(), in, W.data(), o, 0.f,
                                     Y.data(), o);
                             },
                             reps)));
    out.push_back(result(n + " dX", f,
                         time_ms(
                             [&] {
                               sgemm(false, true, R, in, o, 1.f, dY.data(), o, W.data(), o, 0.f,
                                     dX.data(), in);
                             },
                             reps)));
    out.push_back(result(n + " dW", f,
                         time_ms(
                             [&] {
                               sgemm(true, false, in, o, R, 1.f, X.data(), in, dY.data(), o, 0.f,
                                     dW.data(), o);
                             },
                             reps)));
  }
  return out;
}

void print_kernel_results(const std::vector<KernelResult>& r) {
  std::printf("%-34s %10s %9s %9s %9s %8s\n", "kernel", "MFLOP", "ms(med)", "GFLOP/s", "best",
              "GB/s");
  for (const auto& k : r)
    std::printf("%-34s %10.1f %9.3f %9.1f %9.1f %8.1f\n", k.name.c_str(), k.flop / 1e6, k.ms,
                k.gflops, k.gflops_best, k.gbytes_s);
}

}  // namespace nn

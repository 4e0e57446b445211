// The compositional linear layer: compose, per-task-group GEMM forward, backward (the weight grad
// fused with its dΦ/dw mixing), and the plain reference versions.
#include "nn/comp_linear.h"

#include <algorithm>
#include <cstring>

#include "nn/bf16_gemm.h"
#include "nn/tile_gemm.h"
#include "util/error.h"

namespace nn {

namespace {

// row tile of shared layers (one kernel call per tile, OpenMP over tiles); the tile kernels do not
// pack, so small tiles cost nothing and balance the threads
constexpr int kRowTile = 64;

// the row blocks of a task-grouped batch: fixed tiles of kRowTile rows (shared: one weight for all
// rows) or the task groups (block i = task i); f(i, r0, rows) for each non-empty block, OpenMP
// static over the blocks
template <class F>
void for_row_blocks(bool shared, int T, const int* offset, F&& f) {
  const int N = offset[T];
  const int nblocks = shared ? (N + kRowTile - 1) / kRowTile : T;
#pragma omp parallel for schedule(static)
  for (int i = 0; i < nblocks; ++i) {
    const int r0 = shared ? i * kRowTile : offset[i];
    const int rows = shared ? std::min(N, r0 + kRowTile) - r0 : offset[i + 1] - r0;
    if (rows > 0) f(i, r0, rows);
  }
}

// mixing coefficient of set k for task t: w for compositional, 1 for shared, one-hot for per_task
double coef(const CompLinearShape& s, const float* w, int t, int k) {
  switch (s.kind) {
    case LayerKind::compositional:
      return w[(size_t)t * s.K + k];
    case LayerKind::shared:
      return 1.0;
    case LayerKind::per_task:
      return k == t ? 1.0 : 0.0;
  }
  return 0.0;
}

// db (out) = (or +=) column sums of dY (rows, out)
void col_sums(const float* dY, int rows, int out, float* db, bool accumulate) {
  if (!accumulate) std::fill(db, db + out, 0.f);
  for (int r = 0; r < rows; ++r) {
    const float* d = dY + (size_t)r * out;
    for (int j = 0; j < out; ++j) db[j] += d[j];
  }
}

}  // namespace

void CompLinearShape::validate() const {
  if (in <= 0 || out <= 0 || T <= 0 || K <= 0)
    util::fail("comp linear: bad shape in=%d out=%d K=%d T=%d", in, out, K, T);
  if (T > 256) util::fail("comp linear: at most 256 tasks (got %d)", T);
  if (kind == LayerKind::shared && K != 1)
    util::fail("comp linear: shared layer needs K=1 (got %d)", K);
  if (kind == LayerKind::per_task && K != T)
    util::fail("comp linear: per_task layer needs K=T=%d (got K=%d)", T, K);
}

CompLinear::Sizes CompLinear::sizes(const CompLinearShape& s, bool with_grads, int max_rows,
                                    bool bf16) {
  Sizes z;
  const size_t rows = (size_t)std::max(0, max_rows);
  const size_t E = (size_t)s.in * s.out;
  const bool comp = s.kind == LayerKind::compositional;
  z.bf16 = bf16 && s.in % 2 == 0 && s.out % 2 == 0 && s.in >= 64 && s.out >= 64;
  if (comp) {
    if (!z.bf16) z.W = (size_t)s.T * E;  // bf16 layers compose into Wp_ / Wdx_ only
    z.b = (size_t)s.T * s.out;
  }
  // the input grad's workspace: a transposed copy of Φ made by backward (shared, per_task), of
  // W_τ (narrow compositional layers), or the transposes of dY and dX (wide compositional ones);
  // none for bf16 layers (their dX reads Wdx_)
  if (with_grads && !z.bf16 && !comp) z.Wt = (s.kind == LayerKind::shared ? 1 : (size_t)s.T) * E;
  if (with_grads && !z.bf16 && comp) {
    if (s.out <= kDirectDxOut)
      z.Wt = (size_t)s.T * E;
    else
      z.dx_work = rows * (s.in + s.out);
  }
  if (comp && with_grads) {
    const size_t bi = (s.in + kBlockRows - 1) / kBlockRows;
    const size_t bj = (s.out + tg_tile_cols() - 1) / tg_tile_cols();
    z.db = (size_t)s.T * s.out;
    z.dw_vec = bi * bj * s.T * s.K * tg_lanes();
  }
  // bf16: the rounded weights (and, with grads, their rounded transposes), inputs and output grads
  if (z.bf16) {
    const size_t sets = s.kind == LayerKind::shared ? 1 : (size_t)s.T;
    z.Wp = sets * E;
    z.xb = z.xb2 = rows * s.in;
    if (with_grads) {
      z.Wdx = sets * E;
      z.dyb = rows * s.out;
      if (bf16_native()) {
        z.Xp = rows * s.in;
        z.dYp = rows * s.out;
      }
    }
  }
  return z;
}

size_t CompLinear::planned_bytes(const CompLinearShape& shape, bool with_grads, int max_rows,
                                 bool bf16) {
  shape.validate();
  const Sizes z = sizes(shape, with_grads, max_rows, bf16);
  return sizeof(float) * (z.W + z.b + z.Wt + z.dx_work + z.db + z.dw_vec) +
         sizeof(uint16_t) * (z.Wp + z.Wdx + z.xb + z.xb2 + z.dyb + z.Xp + z.dYp);
}

CompLinear::CompLinear(const CompLinearShape& shape, bool with_grads, int max_rows, bool bf16)
    : s_(shape), with_grads_(with_grads), max_rows_(std::max(0, max_rows)) {
  s_.validate();
  const Sizes z = sizes(s_, with_grads, max_rows, bf16);
  bf16_ = z.bf16;
  W_.assign(z.W, 0.f);
  b_.assign(z.b, 0.f);
  Wt_.assign(z.Wt, 0.f);
  dx_work_.assign(z.dx_work, 0.f);
  db_.assign(z.db, 0.f);
  dw_vec_.assign(z.dw_vec, 0.f);
  Wp_.assign(z.Wp, 0);
  Wdx_.assign(z.Wdx, 0);
  xb_.assign(z.xb, 0);
  xb2_.assign(z.xb2, 0);
  dyb_.assign(z.dyb, 0);
  Xp_.assign(z.Xp, 0);
  dYp_.assign(z.dYp, 0);
}

void CompLinear::pack_bf16(const float* phi, const float* w) {
  const int in = s_.in, out = s_.out;
  const size_t E = (size_t)in * out;
  uint16_t* wdx = with_grads_ ? Wdx_.data() : nullptr;
  const int strips = (in + 15) / 16;
  if (s_.kind == LayerKind::compositional) {
    // W_τ = Σ_k w_τk Φ_k straight into both bf16 layouts, in strips of 16 rows of all tasks
#pragma omp parallel for schedule(static)
    for (int b = 0; b < strips; ++b)
      compose_rows_bf16(in, out, s_.K, s_.T, phi, w, Wp_.data(), wdx, b * 16,
                        std::min(in, b * 16 + 16));
    return;
  }
  // shared (one set) and per_task (T sets): each set is its own weight (a composition with w = 1)
  const int sets = s_.kind == LayerKind::shared ? 1 : s_.T;
  const float one = 1.f;
#pragma omp parallel for schedule(static)
  for (int i = 0; i < sets * strips; ++i) {
    const int t = i / strips, b = i % strips;
    compose_rows_bf16(in, out, 1, 1, phi + t * E, &one, Wp_.data() + t * E,
                      wdx ? wdx + t * E : nullptr, b * 16, std::min(in, b * 16 + 16));
  }
}

const uint16_t* CompLinear::round_rows(util::Bf16Buffer& dst, const float* X, int r0,
                                       int rows) const {
  uint16_t* d = dst.data() + (size_t)r0 * s_.in;
  bf16_round_rows(rows, s_.in, X + (size_t)r0 * s_.in, s_.in, d, s_.in);
  return d;
}

int CompLinear::blocks_j() const { return (s_.out + tg_tile_cols() - 1) / tg_tile_cols(); }

const float* CompLinear::task_weight(const float* phi, int t) const {
  const size_t E = (size_t)s_.in * s_.out;
  switch (s_.kind) {
    case LayerKind::compositional:
      return W_.data() + t * E;
    case LayerKind::per_task:
      return phi + t * E;
    case LayerKind::shared:
      return phi;
  }
  return phi;
}

const float* CompLinear::task_bias(const float* phib, int t) const {
  switch (s_.kind) {
    case LayerKind::compositional:
      return b_.data() + (size_t)t * s_.out;
    case LayerKind::per_task:
      return phib + (size_t)t * s_.out;
    case LayerKind::shared:
      return phib;
  }
  return phib;
}

void CompLinear::compose(const float* phi, const float* phib, const float* w) {
  if (s_.kind != LayerKind::compositional) {
    if (bf16_) pack_bf16(phi, nullptr);
    return;
  }
  const int T = s_.T, K = s_.K;
  // W_τ = Σ_k w_τk Φ_k in strips of 16 rows of all tasks (bf16 layers: into their bf16 copies)
  const int in = s_.in, out = s_.out;
  if (bf16_) {
    pack_bf16(phi, w);
  } else {
#pragma omp parallel for schedule(static)
    for (int i0 = 0; i0 < in; i0 += 16)
      compose_rows(in, out, K, T, phi, w, W_.data(), nullptr, i0, std::min(in, i0 + 16));
  }
  // biases: T·K·out, small
  for (int t = 0; t < T; ++t) {
    float* dst = b_.data() + (size_t)t * s_.out;
    for (int j = 0; j < s_.out; ++j) dst[j] = w[(size_t)t * K] * phib[j];
    for (int k = 1; k < K; ++k)
      for (int j = 0; j < s_.out; ++j)
        dst[j] += w[(size_t)t * K + k] * phib[(size_t)k * s_.out + j];
  }
}

void CompLinear::forward(const int* offset, const float* X, const float* phi, const float* phib,
                         float* Y, bool relu) const {
  const int in = s_.in, out = s_.out;
  const size_t E = (size_t)in * out;
  if (bf16_) {
    PACO_CHECK(offset[s_.T] <= max_rows_, "bf16 forward: more rows than the layer was built for");
    // row tiles (shared) or task groups, each rounded to bf16 and then one GEMM
    for_row_blocks(s_.kind == LayerKind::shared, s_.T, offset, [&](int i, int r0, int rows) {
      const int set = set_of(i);
      bf16_linear(rows, out, in, round_rows(xb_, X, r0, rows), in, Wp_.data() + set * E,
                  task_bias(phib, set), relu, Y + (size_t)r0 * out, out);
    });
    return;
  }
  if (s_.kind == LayerKind::shared) {
    // one weight for all rows: fixed row tiles, one GEMM each
    const int N = offset[s_.T];
    const int ntiles = (N + kRowTile - 1) / kRowTile;
#pragma omp parallel for schedule(static)
    for (int i = 0; i < ntiles; ++i) {
      const int r0 = i * kRowTile, rows = std::min(N, r0 + kRowTile) - r0;
      tg_linear(rows, out, in, X + (size_t)r0 * in, in, phi, out, phib, relu, Y + (size_t)r0 * out,
                out);
    }
    return;
  }
  // one GEMM per task group on that task's weights
#pragma omp parallel for schedule(static)
  for (int t = 0; t < s_.T; ++t) {
    const int r0 = offset[t], rows = offset[t + 1] - r0;
    if (rows <= 0) continue;
    tg_linear(rows, out, in, X + (size_t)r0 * in, in, task_weight(phi, t), out, task_bias(phib, t),
              relu, Y + (size_t)r0 * out, out, t + 1 < s_.T ? task_weight(phi, t + 1) : nullptr);
  }
}

void CompLinear::forward_pair(const int* offset1, const float* X1, float* Y1, const int* offset2,
                              const float* X2, float* Y2, const float* phi, const float* phib,
                              bool relu) const {
  // one weight for all rows: nothing to share beyond what each forward's tiles reuse
  if (s_.kind == LayerKind::shared) {
    forward(offset1, X1, phi, phib, Y1, relu);
    forward(offset2, X2, phi, phib, Y2, relu);
    return;
  }
  const int in = s_.in, out = s_.out;
  if (bf16_) {
    PACO_CHECK(offset1[s_.T] <= max_rows_ && offset2[s_.T] <= max_rows_,
               "bf16 forward: more rows than the layer was built for");
    const size_t E = (size_t)in * out;
#pragma omp parallel for schedule(static)
    for (int t = 0; t < s_.T; ++t) {
      const int a0 = offset1[t], na = offset1[t + 1] - a0;
      const int b0 = offset2[t], nb = offset2[t + 1] - b0;
      bf16_linear_pair(na, round_rows(xb_, X1, a0, na), Y1 + (size_t)a0 * out, nb,
                       round_rows(xb2_, X2, b0, nb), Y2 + (size_t)b0 * out, out, in, in,
                       Wp_.data() + t * E, task_bias(phib, t), relu, out);
    }
    return;
  }
#pragma omp parallel for schedule(static)
  for (int t = 0; t < s_.T; ++t) {
    const int a0 = offset1[t], na = offset1[t + 1] - a0;
    const int b0 = offset2[t], nb = offset2[t + 1] - b0;
    tg_linear_pair(na, X1 + (size_t)a0 * in, Y1 + (size_t)a0 * out, nb, X2 + (size_t)b0 * in,
                   Y2 + (size_t)b0 * out, out, in, in, task_weight(phi, t), out, task_bias(phib, t),
                   relu, out, t + 1 < s_.T ? task_weight(phi, t + 1) : nullptr);
  }
}

void CompLinear::backward(const int* offset, const float* X, const float* dY, const float* phi,
                          const float* phib, const float* w, const LayerGrads& g) {
  const int in = s_.in, out = s_.out, T = s_.T;
  const size_t E = (size_t)in * out;
  const int N = offset[T];
  const bool want_dw = g.dw != nullptr && s_.kind == LayerKind::compositional;
  const bool want_dparams = g.dphi != nullptr;
  PACO_CHECK(!want_dparams || g.dphib != nullptr, "dphi and dphib go together");
  PACO_CHECK(with_grads_ || (!want_dparams && !want_dw), "forward-only layer: no dphi or dw");

  // the weight grads first, while dY (just made by the layer above) is in cache, then dX
  if (want_dparams || want_dw) weight_grads(offset, X, dY, phi, phib, w, g);

  // dX_τ = dY_τ W_τᵀ (masked by the ReLU of X when X is a ReLU output)
  if (g.dX) {
    PACO_CHECK(g.dx_col0 >= 0 && g.dx_col0 < in && (g.dx_col0 == 0 || !g.dx_relu_mask),
               "dx_col0 in [0, in), without the ReLU mask");
    PACO_CHECK(with_grads_, "forward-only layer: no dX");
    const int c0 = g.dx_col0, nx = in - c0;  // dX columns computed
    const bool shared = s_.kind == LayerKind::shared;
    if (bf16_) {
      // bf16: dY rounded per row tile (shared) or task group, then dX = dY · Wᵀ on the packed Wᵀ
      // (from its column c0)
      if (N > max_rows_)
        util::fail("comp linear: dX for %d rows, but the layer was built for %d", N, max_rows_);
      for_row_blocks(shared, T, offset, [&](int i, int r0, int rows) {
        uint16_t* dyb = dyb_.data() + (size_t)r0 * out;
        bf16_round_rows(rows, out, dY + (size_t)r0 * out, out, dyb, out);
        bf16_input_grad(rows, nx, out, dyb, out, Wdx_.data() + (size_t)set_of(i) * E + 2 * c0, in,
                        g.dx_relu_mask ? X + (size_t)r0 * in : nullptr, in, g.dX + (size_t)r0 * nx,
                        nx);
      });
    } else if (s_.kind == LayerKind::compositional && direct_dx()) {
      // a narrow layer (a head): W_τᵀ (out, in) is small, so transpose it and run dY_τ W_τᵀ
      // directly (the same sums in the same order as the transposed route below)
#pragma omp parallel for schedule(static)
      for (int t = 0; t < T; ++t) {
        const int r0 = offset[t], rows = offset[t + 1] - r0;
        if (rows <= 0) continue;
        float* wt = Wt_.data() + t * E;
        transpose(in, out, W_.data() + t * E, out, wt, in);
        tg_input_grad(rows, nx, out, dY + (size_t)r0 * out, out, wt + c0, in,
                      g.dx_relu_mask ? X + (size_t)r0 * in : nullptr, in, g.dX + (size_t)r0 * nx,
                      nx);
      }
    } else if (s_.kind == LayerKind::compositional) {
      // dX_τᵀ = W_τ dY_τᵀ on the composed W_τ (in, out) as it is: transpose dY_τ, one GEMM,
      // transpose back (with the ReLU mask). The same sums as dY_τ W_τᵀ, in the same order.
      if (N > max_rows_)
        util::fail("comp linear: dX for %d rows, but the layer was built for %d", N, max_rows_);
      float* yt = dx_work_.data();               // task t's dYᵀ (out, rows) at r0·out
      float* xt = yt + (size_t)max_rows_ * out;  // task t's dXᵀ (nx, rows) at r0·nx
#pragma omp parallel for schedule(static)
      for (int t = 0; t < T; ++t) {
        const int r0 = offset[t], rows = offset[t + 1] - r0;
        if (rows <= 0) continue;
        float* ytt = yt + (size_t)r0 * out;
        float* xtt = xt + (size_t)r0 * nx;
        transpose(rows, out, dY + (size_t)r0 * out, out, ytt, rows);
        tg_linear(nx, rows, out, W_.data() + t * E + (size_t)c0 * out, out, ytt, rows, nullptr,
                  false, xtt, rows);
        transpose_masked(nx, rows, xtt, rows, g.dx_relu_mask ? X + (size_t)r0 * in : nullptr, in,
                         g.dX + (size_t)r0 * nx, nx);
      }
    } else {
      // Wᵀ (out, in) of every set in use: Φ is transposed here
      if (shared) {
#pragma omp parallel for schedule(static)
        for (int i = 0; i < in; i += 16)
          transpose(std::min(16, in - i), out, phi + (size_t)i * out, out, Wt_.data() + i, in);
      } else if (s_.kind == LayerKind::per_task) {
#pragma omp parallel for schedule(static)
        for (int t = 0; t < T; ++t)
          if (offset[t + 1] > offset[t])
            transpose(in, out, phi + t * E, out, Wt_.data() + t * E, in);
      }
      for_row_blocks(shared, T, offset, [&](int i, int r0, int rows) {
        const float* wt = Wt_.data() + (shared ? 0 : (size_t)i * E) + c0;
        tg_input_grad(rows, nx, out, dY + (size_t)r0 * out, out, wt, in,
                      g.dx_relu_mask ? X + (size_t)r0 * in : nullptr, in, g.dX + (size_t)r0 * nx,
                      nx);
      });
    }
  }
}

void CompLinear::weight_grads(const int* offset, const float* X, const float* dY, const float* phi,
                              const float* phib, const float* w, const LayerGrads& g) {
  const int in = s_.in, out = s_.out, T = s_.T, K = s_.K;
  const size_t E = (size_t)in * out;
  const int N = offset[T];
  const bool want_dw = g.dw != nullptr && s_.kind == LayerKind::compositional;
  const bool want_dparams = g.dphi != nullptr;

  // bf16 weight grads: X and dY pair-packed along the rows, per row tile (shared) or task group;
  // needs every group even (a pair never straddles two groups)
  bool bf16_dw = bf16_ && !Xp_.empty() && N <= max_rows_;
  for (int t = 0; t <= T && bf16_dw; ++t) bf16_dw = offset[t] % 2 == 0;
  if (bf16_dw) {
    for_row_blocks(s_.kind == LayerKind::shared, T, offset, [&](int, int r0, int rows) {
      bf16_pack_pairs(rows, in, X + (size_t)r0 * in, in, Xp_.data() + (size_t)r0 * in);
      bf16_pack_pairs(rows, out, dY + (size_t)r0 * out, out, dYp_.data() + (size_t)r0 * out);
    });
  }

  if (s_.kind == LayerKind::shared) {
    // dΦ = Xᵀ dY over all rows (each element one sum over the rows), a block of kBlockRows rows ×
    // one tile panel at a time: the panel of dY stays in L2 across the block's row tiles
    const int nb_i = blocks_i(), nb_j = blocks_j(), cols = tg_tile_cols();
    if (bf16_dw) {
#pragma omp parallel for schedule(static)
      for (int b = 0; b < nb_i * nb_j; ++b) {
        const int i0 = b / nb_j * kBlockRows, j0 = b % nb_j * cols;
        bf16_at_b(std::min(kBlockRows, in - i0), std::min(cols, out - j0), N, Xp_.data() + 2 * i0,
                  in, dYp_.data() + 2 * j0, out, g.accumulate, g.dphi + (size_t)i0 * out + j0, out);
      }
      col_sums(dY, N, out, g.dphib, g.accumulate);
      return;
    }
#pragma omp parallel for schedule(static)
    for (int b = 0; b < nb_i * nb_j; ++b) {
      const int i0 = b / nb_j * kBlockRows, j0 = b % nb_j * cols;
      tg_at_b(std::min(kBlockRows, in - i0), std::min(cols, out - j0), N, X + i0, in, dY + j0, out,
              g.accumulate, g.dphi + (size_t)i0 * out + j0, out);
    }
    col_sums(dY, N, out, g.dphib, g.accumulate);
    return;
  }

  if (s_.kind == LayerKind::per_task) {
    // task τ's set gets its group's gradient directly (an empty group gets 0, or keeps its value)
#pragma omp parallel for schedule(static)
    for (int t = 0; t < T; ++t) {
      const int r0 = offset[t], rows = offset[t + 1] - r0;
      float* dphi = g.dphi + t * E;
      float* dphib = g.dphib + (size_t)t * out;
      if (rows <= 0) {
        if (!g.accumulate) {
          std::fill(dphi, dphi + E, 0.f);
          std::fill(dphib, dphib + out, 0.f);
        }
        continue;
      }
      if (bf16_dw)
        bf16_at_b(in, out, rows, Xp_.data() + (size_t)r0 * in, in, dYp_.data() + (size_t)r0 * out,
                  out, g.accumulate, dphi, out);
      else
        tg_at_b(in, out, rows, X + (size_t)r0 * in, in, dY + (size_t)r0 * out, out, g.accumulate,
                dphi, out);
      col_sums(dY + (size_t)r0 * out, rows, out, dphib, g.accumulate);
    }
    return;
  }

  // compositional: dΦ and ⟨Φ_k, dW_τ⟩ with dW_τ = X_τᵀ dY_τ made tile by tile and mixed in L1
  // (tg_at_b_mix) over a fixed grid of weight blocks (so any thread count gives the same bits),
  // and the per-task column sums db_τ
  float* db = db_.data();
  int active[256];  // T <= 256 (validated); tasks with rows
  int na = 0;
  for (int t = 0; t < T; ++t)
    if (offset[t + 1] > offset[t]) active[na++] = t;
  AtBMix m;
  m.M = in;
  m.N = out;
  m.K = K;
  m.T = T;
  m.offset = offset;
  m.X = X;
  m.ldx = in;
  m.dY = dY;
  m.lddy = out;
  m.w = w;
  m.phi = phi;
  m.dphi = want_dparams ? g.dphi : nullptr;
  m.accumulate = g.accumulate;
  if (bf16_dw) {
    m.Xp = Xp_.data();
    m.dYp = dYp_.data();
  }
  const int L = tg_lanes(), nb_i = blocks_i(), nb_j = blocks_j(), nblocks = nb_i * nb_j;
  const size_t per_block = (size_t)T * K * L;
  float* dwv = dw_vec_.data();  // (blocks, T, K, L)
#pragma omp parallel for schedule(static)
  for (int b = 0; b < nblocks; ++b) {
    const int bi = b / nb_j, bj = b % nb_j;
    AtBMix mb = m;
    mb.dwv = want_dw ? dwv + b * per_block : nullptr;
    if (want_dw) std::fill(mb.dwv, mb.dwv + per_block, 0.f);
    const int i0 = bi * kBlockRows, j0 = bj * tg_tile_cols();
    const int i1 = std::min(in, i0 + kBlockRows), j1 = std::min(out, j0 + tg_tile_cols());
    tg_at_b_mix(mb, i0, i1, j0, j1);
    // the first row of blocks also sums dY's columns [j0, j1) into db_τ
    if (bi == 0)
      for (int a = 0; a < na; ++a) {
        const int t = active[a];
        float* d = db + (size_t)t * out;
        std::fill(d + j0, d + j1, 0.f);
        for (int r = offset[t]; r < offset[t + 1]; ++r) {
          const float* y = dY + (size_t)r * out;
          for (int j = j0; j < j1; ++j) d[j] += y[j];
        }
      }
  }
  // biases: db_k = Σ_τ w_τk db_τ
  if (want_dparams) {
    for (int k = 0; k < K; ++k) {
      float* dst = g.dphib + (size_t)k * out;
      if (!g.accumulate) std::fill(dst, dst + out, 0.f);
      for (int a = 0; a < na; ++a) {
        const int t = active[a];
        const float wk = w[(size_t)t * K + k];
        for (int j = 0; j < out; ++j) dst[j] += wk * db[(size_t)t * out + j];
      }
    }
  }
  // dw_τk += Σ_blocks Σ_lanes partial + ⟨b_k, db_τ⟩, summed in a fixed order
  if (want_dw) {
    for (int a = 0; a < na; ++a) {
      const int t = active[a];
      for (int k = 0; k < K; ++k) {
        float acc = 0.f;
        for (int b = 0; b < nblocks; ++b) {
          const float* v = dwv + b * per_block + ((size_t)t * K + k) * L;
          for (int l = 0; l < L; ++l) acc += v[l];
        }
        const float* bk = phib + (size_t)k * out;
        for (int j = 0; j < out; ++j) acc += bk[j] * db[(size_t)t * out + j];
        g.dw[(size_t)t * K + k] += acc;
      }
    }
  }
}

double CompLinear::forward_flops(int N) const { return 2.0 * N * s_.in * s_.out; }

double CompLinear::backward_flops(int N, bool dx, bool dparams) const {
  return (dx ? 2.0 : 0.0) * N * s_.in * s_.out + (dparams ? 2.0 : 0.0) * N * s_.in * s_.out;
}

void comp_forward_ref(const CompLinearShape& s, const int* offset, const float* X, const float* phi,
                      const float* phib, const float* w, float* Y, bool relu) {
  const size_t E = (size_t)s.in * s.out;
  for (int t = 0; t < s.T; ++t)
    for (int r = offset[t]; r < offset[t + 1]; ++r)
      for (int j = 0; j < s.out; ++j) {
        double y = 0;
        for (int k = 0; k < s.K; ++k) {
          const double c = coef(s, w, t, k);
          if (c == 0.0) continue;
          double acc = phib[(size_t)k * s.out + j];
          for (int i = 0; i < s.in; ++i)
            acc += (double)X[(size_t)r * s.in + i] * phi[k * E + (size_t)i * s.out + j];
          y += c * acc;
        }
        Y[(size_t)r * s.out + j] = (float)(relu && y < 0 ? 0.0 : y);
      }
}

void comp_backward_ref(const CompLinearShape& s, const int* offset, const float* X, const float* dY,
                       const float* phi, const float* phib, const float* w, const LayerGrads& g) {
  const int in = s.in, out = s.out, T = s.T, K = s.K;
  const size_t E = (size_t)in * out;
  std::vector<double> Wt(E), dWt(E), dbt(out);
  std::vector<double> dphi(s.weight_size(), 0.0), dphib(s.bias_size(), 0.0);
  for (int t = 0; t < T; ++t) {
    // this task's composed weights
    std::fill(Wt.begin(), Wt.end(), 0.0);
    for (int k = 0; k < K; ++k) {
      const double c = coef(s, w, t, k);
      for (size_t e = 0; e < E; ++e) Wt[e] += c * phi[k * E + e];
    }
    // dX and the task's dW, db
    std::fill(dWt.begin(), dWt.end(), 0.0);
    std::fill(dbt.begin(), dbt.end(), 0.0);
    for (int r = offset[t]; r < offset[t + 1]; ++r) {
      const float* x = X + (size_t)r * in;
      const float* dy = dY + (size_t)r * out;
      for (int i = 0; i < in; ++i) {
        double acc = 0;
        for (int j = 0; j < out; ++j) {
          acc += (double)dy[j] * Wt[(size_t)i * out + j];
          dWt[(size_t)i * out + j] += (double)x[i] * dy[j];
        }
        if (g.dX && i >= g.dx_col0)
          g.dX[(size_t)r * (in - g.dx_col0) + i - g.dx_col0] =
              (float)(g.dx_relu_mask && x[i] <= 0.f ? 0.0 : acc);
      }
      for (int j = 0; j < out; ++j) dbt[j] += dy[j];
    }
    // mix into the sets and into dw
    for (int k = 0; k < K; ++k) {
      const double c = coef(s, w, t, k);
      for (size_t e = 0; e < E; ++e) dphi[k * E + e] += c * dWt[e];
      for (int j = 0; j < out; ++j) dphib[(size_t)k * out + j] += c * dbt[j];
      if (g.dw && s.kind == LayerKind::compositional) {
        double acc = 0;
        for (size_t e = 0; e < E; ++e) acc += (double)phi[k * E + e] * dWt[e];
        for (int j = 0; j < out; ++j) acc += (double)phib[(size_t)k * out + j] * dbt[j];
        g.dw[(size_t)t * K + k] += (float)acc;
      }
    }
  }
  if (g.dphi) {
    for (size_t e = 0; e < dphi.size(); ++e)
      g.dphi[e] = (float)((g.accumulate ? g.dphi[e] : 0.0) + dphi[e]);
    for (size_t e = 0; e < dphib.size(); ++e)
      g.dphib[e] = (float)((g.accumulate ? g.dphib[e] : 0.0) + dphib[e]);
  }
}

}  // namespace nn

// MLP of compositional layers: parameter layout, init, compose, forward, backward.
#include "nn/mlp.h"

#include <algorithm>
#include <cstring>

#include "util/error.h"

namespace nn {

namespace {

// the config's checks and layer l's shape (shared by the constructor and planned_bytes)
int checked_layers(const MlpConfig& cfg) {
  const int L = (int)cfg.dims.size() - 1;
  if (L < 1) util::fail("mlp: need at least 2 dims (got %d)", (int)cfg.dims.size());
  if ((int)cfg.kinds.size() != L)
    util::fail("mlp: %d layers but %d layer kinds", L, (int)cfg.kinds.size());
  if (cfg.max_rows <= 0) util::fail("mlp: max_rows must be > 0 (got %d)", cfg.max_rows);
  return L;
}
CompLinearShape layer_shape_of(const MlpConfig& cfg, int l) {
  CompLinearShape s;
  s.in = cfg.dims[l];
  s.out = cfg.dims[l + 1];
  s.T = cfg.T;
  s.kind = cfg.kinds[l];
  s.K = s.kind == LayerKind::shared ? 1 : s.kind == LayerKind::per_task ? cfg.T : cfg.K;
  return s;
}

}  // namespace

size_t Mlp::planned_bytes(const MlpConfig& cfg) {
  const int L = checked_layers(cfg);
  size_t bytes = 0, n = 0, acts = 0;
  int max_hidden = 1;
  for (int l = 0; l < L; ++l) {
    const CompLinearShape s = layer_shape_of(cfg, l);
    bytes += CompLinear::planned_bytes(s, !cfg.forward_only, cfg.max_rows, cfg.bf16);
    n += s.param_count();
    acts += (size_t)cfg.max_rows * cfg.dims[l + 1];
    if (l < L - 1) max_hidden = std::max(max_hidden, s.out);
  }
  // params_, acts_ (and acts2_), then with a backward grads_ and the two dbuf_
  size_t floats = n + acts * (cfg.second_batch ? 2 : 1);
  if (!cfg.forward_only) floats += n + 2 * (size_t)cfg.max_rows * max_hidden;
  return bytes + floats * sizeof(float);
}

size_t Mlp::planned_params(const MlpConfig& cfg) {
  const int L = checked_layers(cfg);
  size_t n = 0;
  for (int l = 0; l < L; ++l) n += layer_shape_of(cfg, l).param_count();
  return n;
}

Mlp::Mlp(const MlpConfig& cfg) : cfg_(cfg) {
  const int L = checked_layers(cfg);
  // layers and where their parameters sit in the flat buffer
  size_t n = 0;
  int max_hidden = 1;
  for (int l = 0; l < L; ++l) {
    const CompLinearShape s = layer_shape_of(cfg, l);
    layers_.emplace_back(s, !cfg.forward_only, cfg.max_rows, cfg.bf16);
    off_.push_back(n);
    n += s.param_count();
    if (l < L - 1) max_hidden = std::max(max_hidden, s.out);
  }
  params_.assign(n, 0.f);
  acts_.resize(L);
  for (int l = 0; l < L; ++l) acts_[l].assign((size_t)cfg.max_rows * cfg.dims[l + 1], 0.f);
  if (cfg.second_batch) {
    acts2_.resize(L);
    for (int l = 0; l < L; ++l) acts2_[l].assign((size_t)cfg.max_rows * cfg.dims[l + 1], 0.f);
  }
  if (cfg.forward_only) return;
  grads_.assign(n, 0.f);
  for (auto& d : dbuf_) d.assign((size_t)cfg.max_rows * max_hidden, 0.f);
}

bool Mlp::uses_w() const {
  for (const auto& l : layers_)
    if (l.shape().kind == LayerKind::compositional) return true;
  return false;
}

void Mlp::init(util::Rng& rng, const std::vector<InitSpec>& wspec,
               const std::vector<InitSpec>& bspec, bool identical) {
  const int L = num_layers();
  if ((int)wspec.size() != L || (int)bspec.size() != L)
    util::fail("mlp init: need %d weight and bias specs (got %d, %d)", L, (int)wspec.size(),
               (int)bspec.size());
  for (int l = 0; l < L; ++l) {
    const CompLinearShape& s = layers_[l].shape();
    float* phi = layer_phi(l);
    float* phib = layer_phib(l);
    const size_t E = (size_t)s.in * s.out;
    // identical init draws set 0 only and copies it; otherwise every set is drawn on its own
    const bool copy = identical && s.kind == LayerKind::compositional;
    const int drawn = copy ? 1 : s.K;
    for (int k = 0; k < drawn; ++k) {
      init_matrix(rng, wspec[l], phi + k * E, s.in, s.out);
      init_vector(rng, bspec[l], phib + (size_t)k * s.out, s.out, s.in);
    }
    if (copy) {
      init_identical_sets(phi, s.K, E);
      init_identical_sets(phib, s.K, s.out);
    }
  }
}

void Mlp::compose(const float* w) {
  for (int l = 0; l < num_layers(); ++l)
    if (layers_[l].shape().kind == LayerKind::compositional) {
      PACO_CHECK(w != nullptr, "compositional layer needs w");
      layers_[l].compose(layer_phi(l), layer_phib(l), w);
    } else if (layers_[l].uses_bf16()) {
      layers_[l].compose(layer_phi(l), layer_phib(l), w);
    }
}

void Mlp::forward(const int* offset, const float* x) {
  const int L = num_layers();
  PACO_CHECK(offset[0] == 0 && offset[cfg_.T] <= cfg_.max_rows, "batch exceeds max_rows");
  for (int t = 0; t < cfg_.T; ++t)
    PACO_CHECK(offset[t + 1] >= offset[t], "offsets must not decrease");
  for (int l = 0; l < L; ++l) {
    const float* in = l == 0 ? x : acts_[l - 1].data();
    layers_[l].forward(offset, in, layer_phi(l), layer_phib(l), acts_[l].data(), l < L - 1);
  }
}

void Mlp::forward_pair(const int* offset1, const float* x1, const int* offset2, const float* x2) {
  const int L = num_layers();
  PACO_CHECK(cfg_.second_batch, "forward_pair needs second_batch");
  for (const int* o : {offset1, offset2}) {
    PACO_CHECK(o[0] == 0 && o[cfg_.T] <= cfg_.max_rows, "batch exceeds max_rows");
    for (int t = 0; t < cfg_.T; ++t) PACO_CHECK(o[t + 1] >= o[t], "offsets must not decrease");
  }
  for (int l = 0; l < L; ++l) {
    const float* in1 = l == 0 ? x1 : acts_[l - 1].data();
    const float* in2 = l == 0 ? x2 : acts2_[l - 1].data();
    layers_[l].forward_pair(offset1, in1, acts_[l].data(), offset2, in2, acts2_[l].data(),
                            layer_phi(l), layer_phib(l), l < L - 1);
  }
}

void Mlp::backward(const int* offset, const float* x, const float* dy, const float* w,
                   const MlpGrads& g) {
  const int L = num_layers();
  PACO_CHECK(!cfg_.forward_only, "backward of a forward-only net");
  for (int l = L - 1; l >= 0; --l) {
    const float* in = l == 0 ? x : acts_[l - 1].data();
    const float* dY = l == L - 1 ? dy : dbuf_[l % 2].data();
    LayerGrads lg;
    // the input grad of layer l is the output grad of layer l-1, masked by its ReLU
    lg.dX = l == 0 ? g.dx : dbuf_[(l - 1) % 2].data();
    lg.dx_relu_mask = l > 0;
    lg.dx_col0 = l == 0 ? g.dx_col0 : 0;
    if (g.params) {
      lg.dphi = layer_phi(l) - params_.data() + grads_.data();
      lg.dphib = layer_phib(l) - params_.data() + grads_.data();
      lg.accumulate = g.accumulate;
    }
    lg.dw = g.dw;
    layers_[l].backward(offset, in, dY, layer_phi(l), layer_phib(l), w, lg);
  }
}

void Mlp::keep_rows(const int* rows, int n, bool from_second) {
  PACO_CHECK(!from_second || cfg_.second_batch, "keep_rows: no second batch");
  PACO_CHECK(n <= cfg_.max_rows, "keep_rows: more rows than the net holds");
  int last = -1;
  for (int j = 0; j < n; ++j) {
    if (rows[j] < 0) continue;  // a padding row: left as it is
    PACO_CHECK(rows[j] > last && (from_second || rows[j] >= j) && rows[j] < cfg_.max_rows,
               "keep_rows: rows must ascend, each at or after its new place");
    last = rows[j];
  }
  // row j moves down from rows[j] >= j: in increasing j it never overwrites a row still to move
  for (int l = 0; l < num_layers(); ++l) {
    const size_t w = (size_t)cfg_.dims[l + 1];
    float* a = acts_[l].data();
    const float* src = from_second ? acts2_[l].data() : a;
    for (int j = 0; j < n; ++j)
      if (rows[j] >= 0 && (from_second || rows[j] != j))
        std::memcpy(a + j * w, src + (size_t)rows[j] * w, sizeof(float) * w);
  }
}

double Mlp::forward_flops(int N) const {
  double f = 0;
  for (const auto& l : layers_) f += l.forward_flops(N);
  return f;
}

double Mlp::backward_flops(int N, bool dparams, bool dx_first, int dx_col0) const {
  double f = 0;
  for (int l = 0; l < num_layers(); ++l) f += layers_[l].backward_flops(N, l > 0, dparams);
  // the first layer's input grad over its computed columns only
  const CompLinearShape& s0 = layers_[0].shape();
  if (dx_first) f += 2.0 * N * (s0.in - dx_col0) * s0.out;
  return f;
}

void mlp_forward_ref(const Mlp& net, const int* offset, const float* x, const float* w,
                     std::vector<std::vector<float>>& ys) {
  const int L = net.num_layers();
  const int N = offset[net.config().T];
  ys.resize(L);
  for (int l = 0; l < L; ++l) {
    const CompLinearShape& s = net.layer_shape(l);
    ys[l].assign((size_t)N * s.out, 0.f);
    comp_forward_ref(s, offset, l == 0 ? x : ys[l - 1].data(), net.layer_phi(l), net.layer_phib(l),
                     w, ys[l].data(), l < L - 1);
  }
}

}  // namespace nn

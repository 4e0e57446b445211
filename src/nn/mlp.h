// A stack of compositional linear layers with ReLU between them (none on the output), on
// task-grouped batches. Each layer picks its kind (shared / compositional / per_task), so the
// unified baselines are configurations: MT-SAC = all shared; MH-SAC = shared trunk + per_task
// output; PaCo = all compositional; Output-only PaCo = shared trunk + compositional output.
//
// Model/data split: the config is immutable; parameters and their gradients are two flat float
// buffers owned here (Adam runs over them as one buffer); activations and per-layer workspaces are
// allocated once at construction for max_rows rows. w (T, K) and dw live outside (one w is shared
// by several nets). Nothing allocates after construction.
#pragma once
#include <cstddef>
#include <vector>

#include "nn/comp_linear.h"
#include "nn/init.h"
#include "util/aligned.h"
#include "util/rng.h"

namespace nn {

struct MlpConfig {
  std::vector<int> dims;         // {in, h1, ..., out}: layer l maps dims[l] -> dims[l+1]
  std::vector<LayerKind> kinds;  // one per layer (dims.size() - 1)
  int K = 1;                     // parameter sets of compositional layers
  int T = 1;                     // tasks (row groups); per_task layers get T sets
  int max_rows = 0;              // batch capacity N (rows over all tasks)
  bool forward_only = false;     // no backward (target nets): no gradient buffers or workspace
  bool second_batch = false;     // also keeps a second batch's activations (forward_pair)
  bool bf16 = false;             // hidden-to-hidden layers compute in bf16 (CompLinear::uses_bf16)
};

// what one backward computes
struct MlpGrads {
  bool params = true;       // dΦ/db of every layer into grads()
  bool accumulate = false;  // grads(): false overwrites, true adds
  float* dw = nullptr;      // (T, K) accumulated (+=) grads of w; null skips
  float* dx = nullptr;      // (N, dims[0] - dx_col0) overwritten grad of the input; null skips
  int dx_col0 = 0;          // only input columns [dx_col0, dims[0]) go into dx (the action part
                            // of a critic's input: saves the obs columns' share of the GEMM)
};

class Mlp {
 public:
  Mlp() = default;
  explicit Mlp(const MlpConfig& cfg);  // throws util::Error on an inconsistent config
  // the bytes such a net allocates (parameters, grads, activations, every layer's workspace;
  // what its constructor charges to the memory budget), without allocating them
  static size_t planned_bytes(const MlpConfig& cfg);
  // num_params() of such a net, without building it
  static size_t planned_params(const MlpConfig& cfg);

  const MlpConfig& config() const { return cfg_; }
  int num_layers() const { return (int)layers_.size(); }
  const CompLinearShape& layer_shape(int l) const { return layers_[l].shape(); }
  size_t num_params() const { return params_.size(); }
  bool uses_w() const;  // any compositional layer

  float* params() { return params_.data(); }  // (num_params) flat, layer by layer: phi then phib
  const float* params() const { return params_.data(); }
  float* grads() { return grads_.data(); }  // (num_params) same layout; empty if forward_only
  const float* grads() const { return grads_.data(); }
  float* layer_phi(int l) { return params_.data() + off_[l]; }  // (K, in, out)
  float* layer_phib(int l) { return layer_phi(l) + layers_[l].shape().weight_size(); }  // (K, out)
  const float* layer_phi(int l) const { return params_.data() + off_[l]; }
  const float* layer_phib(int l) const { return layer_phi(l) + layers_[l].shape().weight_size(); }

  // initialise layer l's weights with wspec and its bias with bspec; identical copies set 0 to all
  // sets of compositional layers (the paper's identical init)
  void init(util::Rng& rng, const std::vector<InitSpec>& wspec, const std::vector<InitSpec>& bspec,
            bool identical);

  // compose every compositional layer from w (T, K) and make the bf16 copies of bf16 layers; call
  // after params or w change, before forward. No-op for nets without compositional or bf16 layers
  // (w may be null when no layer is compositional).
  void compose(const float* w);

  // forward over a task-grouped batch: offset (T+1), x (N, dims[0]) with N = offset[T] ≤ max_rows.
  // Keeps every activation for backward; the result is output().
  void forward(const int* offset, const float* x);
  // the same forward on two batches at once, each layer's weights read once for both: batch 1's
  // activations are kept as forward()'s, batch 2's as the second batch's (needs second_batch)
  void forward_pair(const int* offset1, const float* x1, const int* offset2, const float* x2);
  const float* output2() const { return acts2_.back().data(); }  // (N2, dims.back())

  const float* output() const { return acts_.back().data(); }       // (N, dims.back())
  const float* activation(int l) const { return acts_[l].data(); }  // (N, dims[l+1]) post-ReLU

  // keep only rows[0..n) (ascending) of the last forward's activations, moved to rows 0..n-1: a
  // backward may then run over that gathered batch (its own offsets and x rows). A row of -1 is
  // padding: that place keeps whatever activation it holds (give it a zero output grad).
  // from_second: the rows come from the second batch of the last forward_pair.
  void keep_rows(const int* rows, int n, bool from_second = false);

  // backward of the last forward (same offset and x): dy (N, dims.back()) = dL/d(output);
  // w (T, K) as composed (null if !uses_w()). Computes what g asks for.
  void backward(const int* offset, const float* x, const float* dy, const float* w,
                const MlpGrads& g);

  // GEMM FLOPs of one forward / backward over N rows (backward: dparams and dx as asked)
  double forward_flops(int N) const;
  double backward_flops(int N, bool dparams, bool dx_first, int dx_col0 = 0) const;

 private:
  MlpConfig cfg_;
  std::vector<CompLinear> layers_;
  std::vector<size_t> off_;               // (L) offset of layer l's phi in params_
  util::FloatBuffer params_;              // (num_params)
  util::FloatBuffer grads_;               // (num_params)
  std::vector<util::FloatBuffer> acts_;   // acts_[l]: (max_rows, dims[l+1]) layer l's output
  std::vector<util::FloatBuffer> acts2_;  // the same for the second batch (second_batch only)
  util::FloatBuffer dbuf_[2];             // (max_rows, max hidden) ping-pong grads of activations
};

// the same stack with the reference layers (for tests): forward into ys[l] (N, dims[l+1]) each
void mlp_forward_ref(const Mlp& net, const int* offset, const float* x, const float* w,
                     std::vector<std::vector<float>>& ys);

}  // namespace nn

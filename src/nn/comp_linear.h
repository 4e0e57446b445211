// The compositional linear layer (PaCo): K parameter sets Φ_k (in, out) and biases b_k (out); task
// τ uses W_τ = Σ_k w_τk Φ_k and b_τ = Σ_k w_τk b_k. Batches are row-major and grouped by task: task
// t owns rows [offset[t], offset[t+1]) (a group may be empty), so the forward is one GEMM per task
// group on the composed weights instead of K GEMMs per row.
//
// Three kinds share one code path (the unified baselines of the paper):
//   compositional: K sets mixed by w (T, K) (PaCo);
//   shared:        K = 1 and w ≡ 1: one GEMM over all rows (MT-SAC, shared trunks);
//   per_task:      K = T and a fixed one-hot w: task τ uses set τ directly, nothing is composed
//                  (single-task SAC, MH-SAC's per-task output layer).
// Parameter layout (both kinds of weights in one flat buffer owned by the net): phi (K, in, out)
// then phib (K, out). Composed weights have the per_task layout (T, in, out), (T, out).
//
// Gradient semantics (explicit, see LayerGrads): dX is overwritten; dΦ/db are overwritten or
// accumulated by flag; dw is always accumulated (one w is shared by several nets: zero it once).
#pragma once
#include <cstddef>

#include "util/aligned.h"

namespace nn {

enum class LayerKind { shared, compositional, per_task };

// immutable shape of one layer
struct CompLinearShape {
  int in = 0;   // input features
  int out = 0;  // output features
  int K = 1;    // parameter sets (1 for shared, T for per_task)
  int T = 1;    // tasks (number of row groups)
  LayerKind kind = LayerKind::shared;

  size_t weight_size() const { return (size_t)K * in * out; }  // phi (K, in, out)
  size_t bias_size() const { return (size_t)K * out; }         // phib (K, out)
  size_t param_count() const { return weight_size() + bias_size(); }
  // the K this kind requires (validates the shape; throws util::Error when inconsistent)
  void validate() const;
};

// what backward computes and where it goes (null pointer = not computed)
struct LayerGrads {
  float* dX = nullptr;        // (N, in - dx_col0) overwritten; null skips it (first layer)
  bool dx_relu_mask = false;  // multiply dX by (X > 0): X is the previous layer's ReLU output
  float* dphi = nullptr;      // (K, in, out) weight grads; null skips dΦ and db
  float* dphib = nullptr;     // (K, out) bias grads (set together with dphi)
  bool accumulate = false;    // dphi/dphib: false overwrites (=), true adds (+=)
  float* dw = nullptr;        // (T, K) grads of w, ALWAYS accumulated (+=); compositional only
  int dx_col0 = 0;            // only input columns [dx_col0, in) of dX (e.g. a critic's action)
};

// one layer: its shape and its workspace (composed weights, per-task grads), allocated once for
// all T tasks at construction. Parameters are passed in (they live in the net's flat buffer).
class CompLinear {
 public:
  CompLinear() = default;
  // with_grads = false: a forward-only layer (a target net) without the backward's workspace;
  // max_rows: the most rows a compositional layer's dX is asked for (its transposes' workspace)
  // bf16: run the forward, the input grad and (on AVX-512 BF16, when every row group is even)
  // the weight grads on bf16 operands (see bf16_gemm.h) where the layer qualifies (uses_bf16());
  // parameters and their gradients stay fp32
  explicit CompLinear(const CompLinearShape& shape, bool with_grads = true, int max_rows = 0,
                      bool bf16 = false);
  // the bytes of workspace such a layer allocates (what the constructor charges to the memory
  // budget), without allocating it
  static size_t planned_bytes(const CompLinearShape& shape, bool with_grads, int max_rows,
                              bool bf16);

  const CompLinearShape& shape() const { return s_; }
  // whether this layer computes in bf16: asked for, and a hidden-to-hidden layer (in and out even
  // and >= 64; input layers and heads stay fp32). Such a layer needs compose() after every change
  // of its parameters (or w), whatever its kind: compose() makes the bf16 copies of the weights.
  bool uses_bf16() const { return bf16_; }

  // W_τ = Σ_k w_τk Φ_k, b_τ = Σ_k w_τk b_k for every task into the workspace; phi (K, in, out),
  // phib (K, out), w (T, K). No-op for shared and per_task (they use phi directly) unless the
  // layer uses bf16: then it also rounds every weight in use into its bf16 copies.
  void compose(const float* phi, const float* phib, const float* w);

  // the weights the forward uses for task t: composed (compositional), phi_t (per_task), phi
  // (shared)
  const float* task_weight(const float* phi, int t) const;  // (in, out)
  const float* task_bias(const float* phib, int t) const;   // (out)

  // Y_τ = X_τ W_τ + b_τ (ReLU applied when relu) for every task group; offset (T+1),
  // X (N, in), Y (N, out), N = offset[T]. Compositional layers need compose() first.
  void forward(const int* offset, const float* X, const float* phi, const float* phib, float* Y,
               bool relu) const;

  // the forward of two task-grouped batches (offset1, X1 → Y1 and offset2, X2 → Y2) at once: each
  // task's weights are read once for both its groups
  void forward_pair(const int* offset1, const float* X1, float* Y1, const int* offset2,
                    const float* X2, float* Y2, const float* phi, const float* phib,
                    bool relu) const;

  // gradients from dY (N, out) = dL/d(pre-activation output), X (N, in) the forward's input,
  // phi/phib/w as in the forward (w only read for compositional; may be null otherwise).
  // Computes what g asks for: dX_τ = dY_τ W_τᵀ, dW_τ = X_τᵀ dY_τ, db_τ = Σ_rows dY_τ,
  // dΦ_k = Σ_τ w_τk dW_τ, db_k = Σ_τ w_τk db_τ, dw_τk += ⟨Φ_k, dW_τ⟩ + ⟨b_k, db_τ⟩.
  void backward(const int* offset, const float* X, const float* dY, const float* phi,
                const float* phib, const float* w, const LayerGrads& g);

  // GEMM FLOPs (2·M·N·K) of one forward / of one backward with the given parts, for N rows
  double forward_flops(int N) const;
  double backward_flops(int N, bool dx, bool dparams) const;

 private:
  // backward's dΦ, db and dw (what g asks for)
  void weight_grads(const int* offset, const float* X, const float* dY, const float* phi,
                    const float* phib, const float* w, const LayerGrads& g);

  // the bf16 copies of the weights in use: sets = T (compositional: composed from phi and w,
  // per_task) or 1 (shared)
  void pack_bf16(const float* phi, const float* w);
  // rows [r0, r0 + rows) of the layer input X rounded into the same rows of dst (returned)
  const uint16_t* round_rows(util::Bf16Buffer& dst, const float* X, int r0, int rows) const;
  int set_of(int t) const { return s_.kind == LayerKind::shared ? 0 : t; }

  // element counts of every workspace buffer, from the constructor's arguments (one function
  // for the constructor and planned_bytes, so the plan is what gets allocated)
  struct Sizes {
    bool bf16 = false;  // the layer computes in bf16 (uses_bf16())
    size_t W = 0, b = 0, Wt = 0, dx_work = 0, db = 0, dw_vec = 0;       // floats
    size_t Wp = 0, Wdx = 0, xb = 0, xb2 = 0, dyb = 0, Xp = 0, dYp = 0;  // bf16 values
  };
  static Sizes sizes(const CompLinearShape& s, bool with_grads, int max_rows, bool bf16);

  CompLinearShape s_;
  bool with_grads_ = true;
  bool bf16_ = false;
  util::Bf16Buffer Wp_;   // (sets, in/2, out, 2) W pair-packed along in: the forward's B
  util::Bf16Buffer Wdx_;  // (sets, out/2, in, 2) Wᵀ pair-packed along out: the input grad's B
  mutable util::Bf16Buffer xb_, xb2_;  // (max_rows, in) the forward's inputs in bf16 (2: pair)
  util::Bf16Buffer dyb_;               // (max_rows, out) the output grad in bf16
  // (max_rows, in) and (max_rows, out): X and dY pair-packed along the rows, per row group (the
  // weight grads' operands; AVX-512 BF16 builds)
  util::Bf16Buffer Xp_, dYp_;
  util::FloatBuffer W_;  // (T, in, out) composed weights (compositional fp32 only)
  util::FloatBuffer b_;  // (T, out) composed biases (compositional only)
  // (T or 1, out, in) transposed weights for dX: Φ (shared and per_task) or W_τ (compositional
  // with direct_dx()), with grads
  util::FloatBuffer Wt_;
  int max_rows_ = 0;
  // (max_rows, out + in) compositional dX of a wide layer: dYᵀ and dXᵀ per task
  util::FloatBuffer dx_work_;
  // a compositional layer this narrow (a head) gets dX from W_τᵀ: transposing W_τ (in·out) costs
  // less than transposing dY and dXᵀ (rows·(in + out))
  static constexpr int kDirectDxOut = 16;
  bool direct_dx() const { return s_.out <= kDirectDxOut; }
  util::FloatBuffer db_;  // (T, out) per-task bias grads (compositional only)
  util::FloatBuffer dw_vec_;  // (blocks, T, K, lanes) per-block ⟨Φ_k, dW_τ⟩ lanes, fixed-order sum
  // the fixed grid of weight blocks of the fused weight grad: kBlockRows rows × one tile panel
  static constexpr int kBlockRows = 80;
  int blocks_i() const { return (s_.in + kBlockRows - 1) / kBlockRows; }
  int blocks_j() const;
};

// plain reference implementations (per-row loops in double, composing on the fly); same contracts
void comp_forward_ref(const CompLinearShape& s, const int* offset, const float* X, const float* phi,
                      const float* phib, const float* w, float* Y, bool relu);
void comp_backward_ref(const CompLinearShape& s, const int* offset, const float* X, const float* dY,
                       const float* phi, const float* phib, const float* w, const LayerGrads& g);

}  // namespace nn

// A multilayer perceptron with tanh hidden layers and a linear output, evaluated on a batch of
// samples at once (one sample per column, so every layer is one matrix-matrix product).
//
// The parameters are not owned: they live in a flat vector (the actor-critic's, which Adam and
// the gradient-norm clipping see as one block) at offsets this class computes. Layer l stores its
// weight matrix W_l (out_l x in_l, column-major) followed by its bias b_l (out_l entries).
//
// A workspace sized once for the largest batch holds the activations of a forward pass, which the
// backward pass reads; neither pass allocates (the products write into the workspace's columns).
#pragma once

#include <vector>

#include "bb/core/linalg.h"
#include "bb/core/random.h"

namespace bb {

class Mlp {
 public:
  // input >= 1, output >= 1, every hidden width >= 1 (std::invalid_argument otherwise).
  Mlp(int input, std::vector<int> hidden, int output);

  int input_dim() const { return widths_.front(); }
  int output_dim() const { return widths_.back(); }
  const std::vector<int>& hidden() const { return hidden_; }
  int layers() const { return static_cast<int>(widths_.size()) - 1; }
  // The number of doubles the parameters occupy.
  int param_count() const { return offsets_.back(); }

  // Orthogonal initialisation (Saxe et al. 2014), as CleanRL's layer_init: each W_l is a random
  // orthogonal matrix (QR of a Gaussian one, signs fixed by R's diagonal) scaled by `hidden_gain`
  // for the hidden layers and `output_gain` for the last; biases 0. Deterministic in `rng`.
  void InitOrthogonal(double* params, double hidden_gain, double output_gain, Rng& rng) const;

  struct Workspace {
    Workspace(const Mlp& mlp, int max_batch);
    int max_batch;
    std::vector<Mat> activations;  // per hidden layer: out_l x max_batch, tanh outputs
    Mat output;                    // output_dim x max_batch
    std::vector<Mat> deltas;       // per hidden layer: the gradient w.r.t. its pre-activation
  };

  // ws.output.leftCols(b) = the network on the b = x.cols() <= ws.max_batch columns of x.
  void Forward(const double* params, const MatRef& x, Workspace& ws) const;
  // After Forward on the same x: grad (param_count() entries) += d(loss)/d(params) given
  // d_output = d(loss)/d(output) (output_dim x b). When d_input is non-null it receives
  // d(loss)/d(x) (input_dim x b; for tests). Allocation-free.
  void Backward(const double* params, const MatRef& x, const MatRef& d_output, Workspace& ws,
                double* grad, Eigen::Ref<Mat>* d_input = nullptr) const;

  // Multiply-adds of one forward pass per sample (the flop count is twice this).
  double MultiplyAddsPerSample() const;

 private:
  std::vector<int> hidden_;
  std::vector<int> widths_;   // input, hidden..., output
  std::vector<int> offsets_;  // offsets_[l]: start of W_l; offsets_.back() = param_count()
};

}  // namespace bb

#include "bb/policies/mlp.h"

#include <fmt/format.h>

#include <stdexcept>

namespace bb {
namespace {

using ConstMatMap = Eigen::Map<const Mat>;
using MatMap = Eigen::Map<Mat>;
using ConstVecMap = Eigen::Map<const Vec>;
using VecMap = Eigen::Map<Vec>;

}  // namespace

Mlp::Mlp(int input, std::vector<int> hidden, int output) : hidden_(std::move(hidden)) {
  if (input < 1 || output < 1) {
    throw std::invalid_argument(
        fmt::format("Mlp: input {} and output {} must be >= 1", input, output));
  }
  widths_.push_back(input);
  for (int width : hidden_) {
    if (width < 1) throw std::invalid_argument(fmt::format("Mlp: hidden width {} < 1", width));
    widths_.push_back(width);
  }
  widths_.push_back(output);
  offsets_.push_back(0);
  for (int l = 0; l < layers(); ++l) {
    offsets_.push_back(offsets_.back() + widths_[l + 1] * widths_[l] + widths_[l + 1]);
  }
}

void Mlp::InitOrthogonal(double* params, double hidden_gain, double output_gain, Rng& rng) const {
  for (int l = 0; l < layers(); ++l) {
    const Eigen::Index rows = widths_[l + 1], cols = widths_[l];
    // Orthonormal columns of a tall Gaussian matrix (or rows of a wide one, via its transpose).
    const Eigen::Index tall = std::max(rows, cols), wide = std::min(rows, cols);
    Mat gaussian(tall, wide);
    for (Eigen::Index j = 0; j < wide; ++j) {
      for (Eigen::Index i = 0; i < tall; ++i) gaussian(i, j) = StandardNormal(rng);
    }
    Eigen::HouseholderQR<Mat> qr(gaussian);
    Mat q = qr.householderQ() * Mat::Identity(tall, wide);
    // Fixes the signs so that Q is uniformly (Haar) distributed, as torch's orthogonal_ does.
    const Mat r = qr.matrixQR().topLeftCorner(wide, wide);
    for (Eigen::Index j = 0; j < wide; ++j) {
      if (r(j, j) < 0) q.col(j) = -q.col(j);
    }
    const double gain = l + 1 == layers() ? output_gain : hidden_gain;
    MatMap w(params + offsets_[l], rows, cols);
    if (rows >= cols) {
      w = gain * q;
    } else {
      w = gain * q.transpose();
    }
    VecMap(params + offsets_[l] + rows * cols, rows).setZero();
  }
}

Mlp::Workspace::Workspace(const Mlp& mlp, int max_batch_in)
    : max_batch(max_batch_in), output(Mat::Zero(mlp.output_dim(), max_batch_in)) {
  if (max_batch < 1) throw std::invalid_argument("Mlp::Workspace: max_batch < 1");
  for (int width : mlp.hidden()) {
    activations.push_back(Mat::Zero(width, max_batch));
    deltas.push_back(Mat::Zero(width, max_batch));
  }
}

void Mlp::Forward(const double* params, const MatRef& x, Workspace& ws) const {
  const Eigen::Index b = x.cols();
  if (x.rows() != input_dim() || b > ws.max_batch) {
    throw std::invalid_argument(
        fmt::format("Mlp::Forward: input {} x {} for a network of input "
                    "{} and a workspace of {} columns",
                    x.rows(), b, input_dim(), ws.max_batch));
  }
  for (int l = 0; l < layers(); ++l) {
    const Eigen::Index rows = widths_[l + 1], cols = widths_[l];
    const ConstMatMap w(params + offsets_[l], rows, cols);
    const ConstVecMap bias(params + offsets_[l] + rows * cols, rows);
    auto out = l + 1 == layers() ? ws.output.leftCols(b) : ws.activations[l].leftCols(b);
    if (l == 0) {
      out.noalias() = w * x;
    } else {
      out.noalias() = w * ws.activations[l - 1].leftCols(b);
    }
    out.colwise() += bias;
    if (l + 1 < layers()) out = out.array().tanh();
  }
}

void Mlp::Backward(const double* params, const MatRef& x, const MatRef& d_output, Workspace& ws,
                   double* grad, Eigen::Ref<Mat>* d_input) const {
  const Eigen::Index b = x.cols();
  if (d_output.rows() != output_dim() || d_output.cols() != b) {
    throw std::invalid_argument("Mlp::Backward: d_output does not match the forward pass");
  }
  for (int l = layers() - 1; l >= 0; --l) {
    const Eigen::Index rows = widths_[l + 1], cols = widths_[l];
    const ConstMatMap w(params + offsets_[l], rows, cols);
    MatMap dw(grad + offsets_[l], rows, cols);
    VecMap db(grad + offsets_[l] + rows * cols, rows);
    // delta: d(loss)/d(pre-activation of layer l), rows x b.
    const auto delta = [&]() -> Eigen::Ref<const Mat> {
      if (l + 1 == layers()) return d_output;
      return ws.deltas[l].leftCols(b);
    }();
    if (l == 0) {
      dw.noalias() += delta * x.transpose();
    } else {
      dw.noalias() += delta * ws.activations[l - 1].leftCols(b).transpose();
    }
    db.noalias() += delta.rowwise().sum();
    if (l > 0) {
      // Through W_l, then through the tanh of layer l - 1: tanh' = 1 - tanh^2.
      auto below = ws.deltas[l - 1].leftCols(b);
      below.noalias() = w.transpose() * delta;
      below.array() *= 1 - ws.activations[l - 1].leftCols(b).array().square();
    } else if (d_input != nullptr) {
      d_input->noalias() = w.transpose() * delta;
    }
  }
}

double Mlp::MultiplyAddsPerSample() const {
  double total = 0;
  for (int l = 0; l < layers(); ++l) total += static_cast<double>(widths_[l + 1]) * widths_[l];
  return total;
}

}  // namespace bb

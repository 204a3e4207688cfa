// The batched MLP: Backward against central differences of a scalar function of the output,
// a batch against its columns one by one, the size checks, and the orthogonal initialisation.
#include "bb/policies/mlp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "bb/core/random.h"
#include "support/random_matrices.h"

namespace bb {
namespace {

using testing::RandomGaussian;

// Where layer l's weight matrix starts in the flat parameters (its bias follows it): the layout
// the header documents, recomputed here from the widths.
std::vector<int> LayerOffsets(const Mlp& mlp) {
  std::vector<int> widths{mlp.input_dim()};
  widths.insert(widths.end(), mlp.hidden().begin(), mlp.hidden().end());
  widths.push_back(mlp.output_dim());
  std::vector<int> offsets{0};
  for (std::size_t l = 0; l + 1 < widths.size(); ++l) {
    offsets.push_back(offsets.back() + widths[l + 1] * widths[l] + widths[l + 1]);
  }
  return offsets;
}

Vec RandomParams(const Mlp& mlp, Rng& rng, double scale) {
  return scale * RandomGaussian(rng, mlp.param_count(), 1).col(0);
}

// f = sum over the batch of <output_j, weights_j>: d f / d output = weights.
double Objective(const Mlp& mlp, const Vec& params, const Mat& x, const Mat& weights) {
  Mlp::Workspace ws(mlp, static_cast<int>(x.cols()));
  mlp.Forward(params.data(), x, ws);
  return ws.output.leftCols(x.cols()).cwiseProduct(weights).sum();
}

struct GradientCase {
  std::vector<int> hidden;
  int batch;
};

class MlpGradientTest : public ::testing::TestWithParam<GradientCase> {};

// Central differences with h = 1e-6 have a truncation error of order h^2 |f'''| ~ 1e-12 and a
// rounding error of order eps |f| / h ~ 1e-10 for these O(1) values, so 1e-7 relative to the
// largest entry leaves a wide margin while a wrong term (a missing tanh', a transposed product)
// is off by O(1).
TEST_P(MlpGradientTest, BackwardMatchesCentralDifferences) {
  const GradientCase& c = GetParam();
  const Mlp mlp(3, c.hidden, 2);
  Rng rng = MakeRng(11, {static_cast<std::uint64_t>(c.batch), c.hidden.size()});
  const Vec params = RandomParams(mlp, rng, 0.7);
  const Mat x = RandomGaussian(rng, 3, c.batch);
  const Mat weights = RandomGaussian(rng, 2, c.batch);

  Mlp::Workspace ws(mlp, c.batch + 2);  // a workspace wider than the batch
  mlp.Forward(params.data(), x, ws);
  // Backward adds to grad: start from an offset and subtract it afterwards.
  const Vec offset = RandomGaussian(rng, mlp.param_count(), 1).col(0);
  Vec grad = offset;
  Mat d_input = Mat::Zero(3, c.batch);
  Eigen::Ref<Mat> d_input_ref(d_input);
  mlp.Backward(params.data(), x, weights, ws, grad.data(), &d_input_ref);
  grad -= offset;

  const double h = 1e-6;
  Vec numeric(mlp.param_count());
  for (int k = 0; k < mlp.param_count(); ++k) {
    Vec plus = params, minus = params;
    plus(k) += h;
    minus(k) -= h;
    numeric(k) = (Objective(mlp, plus, x, weights) - Objective(mlp, minus, x, weights)) / (2 * h);
  }
  const double scale = std::max(1.0, numeric.cwiseAbs().maxCoeff());
  for (int k = 0; k < mlp.param_count(); ++k) {
    EXPECT_NEAR(grad(k), numeric(k), 1e-7 * scale) << "parameter " << k;
  }

  Mat numeric_input(3, c.batch);
  for (int j = 0; j < c.batch; ++j) {
    for (int i = 0; i < 3; ++i) {
      Mat plus = x, minus = x;
      plus(i, j) += h;
      minus(i, j) -= h;
      numeric_input(i, j) =
          (Objective(mlp, params, plus, weights) - Objective(mlp, params, minus, weights)) /
          (2 * h);
    }
  }
  const double input_scale = std::max(1.0, numeric_input.cwiseAbs().maxCoeff());
  EXPECT_LT((d_input - numeric_input).cwiseAbs().maxCoeff(), 1e-7 * input_scale);
}

INSTANTIATE_TEST_SUITE_P(Architectures, MlpGradientTest,
                         ::testing::Values(GradientCase{{}, 1}, GradientCase{{5}, 1},
                                           GradientCase{{5, 4}, 1}, GradientCase{{5, 4}, 3},
                                           GradientCase{{4, 6, 3}, 8}));

// A batch against the same samples one column at a time. Eigen evaluates the batch with a
// matrix-matrix kernel and a single column with a matrix-vector kernel, whose blocking and
// vectorisation sum the products of a row in a different order, so the two need not agree bit
// for bit: they agree to a few ulps of the largest term. With O(1) weights and inputs and at most
// 16 terms per sum, 1e-13 absolute is a few hundred ulps, far below any real disagreement.
TEST(MlpTest, ABatchEqualsItsColumnsOneByOne) {
  const Mlp mlp(6, {16, 16}, 3);
  Rng rng = MakeRng(5, {});
  const Vec params = RandomParams(mlp, rng, 0.5);
  const Mat x = RandomGaussian(rng, 6, 9);
  Mlp::Workspace batch(mlp, 9), single(mlp, 1);
  mlp.Forward(params.data(), x, batch);
  double largest_difference = 0;
  for (int j = 0; j < 9; ++j) {
    mlp.Forward(params.data(), x.col(j), single);
    largest_difference = std::max(
        largest_difference, (single.output.col(0) - batch.output.col(j)).cwiseAbs().maxCoeff());
  }
  // Measured: 4.4e-16 here (2 ulps of the largest output), so not bit for bit.
  EXPECT_LT(largest_difference, 1e-13);
}

TEST(MlpTest, RefusesBadSizes) {
  EXPECT_THROW(Mlp(0, {4}, 2), std::invalid_argument);
  EXPECT_THROW(Mlp(3, {4}, 0), std::invalid_argument);
  EXPECT_THROW(Mlp(3, {4, 0}, 2), std::invalid_argument);
  const Mlp mlp(3, {4}, 2);
  EXPECT_THROW(Mlp::Workspace(mlp, 0), std::invalid_argument);
  Mlp::Workspace ws(mlp, 4);
  const Vec params = Vec::Zero(mlp.param_count());
  EXPECT_THROW(mlp.Forward(params.data(), Mat::Zero(2, 3), ws), std::invalid_argument);
  EXPECT_THROW(mlp.Forward(params.data(), Mat::Zero(4, 3), ws), std::invalid_argument);
  EXPECT_THROW(mlp.Forward(params.data(), Mat::Zero(3, 5), ws), std::invalid_argument);
  EXPECT_NO_THROW(mlp.Forward(params.data(), Mat::Zero(3, 4), ws));
  Vec grad = Vec::Zero(mlp.param_count());
  EXPECT_THROW(mlp.Backward(params.data(), Mat::Zero(3, 4), Mat::Zero(2, 3), ws, grad.data()),
               std::invalid_argument);
  EXPECT_THROW(mlp.Backward(params.data(), Mat::Zero(3, 4), Mat::Zero(1, 4), ws, grad.data()),
               std::invalid_argument);
}

TEST(MlpTest, CountsItsParametersAndMultiplyAdds) {
  const Mlp mlp(3, {5, 4}, 2);
  EXPECT_EQ(mlp.layers(), 3);
  EXPECT_EQ(mlp.param_count(), (5 * 3 + 5) + (4 * 5 + 4) + (2 * 4 + 2));
  EXPECT_EQ(mlp.MultiplyAddsPerSample(), 5 * 3 + 4 * 5 + 2 * 4);
  EXPECT_EQ(LayerOffsets(mlp).back(), mlp.param_count());
}

// Layer by layer: a tall W (out > in) has orthonormal columns times the gain, a wide one
// orthonormal rows, a square one both; biases are zero and nothing outside the block is written.
TEST(MlpTest, OrthogonalInitialisationHasTheGainsAndZeroBiases) {
  const Mlp mlp(3, {8, 8}, 2);  // layers 8 x 3 (tall), 8 x 8 (square), 2 x 8 (wide)
  const double hidden_gain = std::numbers::sqrt2, output_gain = 0.01;
  const double sentinel = 123.25;
  Vec params = Vec::Constant(mlp.param_count() + 4, sentinel);
  Rng rng = MakeRng(7, {});
  mlp.InitOrthogonal(params.data(), hidden_gain, output_gain, rng);
  const std::vector<int> offsets = LayerOffsets(mlp);
  const std::vector<std::pair<int, int>> shapes = {{8, 3}, {8, 8}, {2, 8}};
  for (int l = 0; l < 3; ++l) {
    const auto [rows, cols] = shapes[static_cast<std::size_t>(l)];
    const double gain = l == 2 ? output_gain : hidden_gain;
    const Eigen::Map<const Mat> w(params.data() + offsets[static_cast<std::size_t>(l)], rows, cols);
    if (rows >= cols) {
      const Mat gram = w.transpose() * w;
      EXPECT_LT((gram - gain * gain * Mat::Identity(cols, cols)).cwiseAbs().maxCoeff(), 1e-12)
          << "layer " << l;
    }
    if (rows <= cols) {
      const Mat gram = w * w.transpose();
      EXPECT_LT((gram - gain * gain * Mat::Identity(rows, rows)).cwiseAbs().maxCoeff(), 1e-12)
          << "layer " << l;
    }
    const Eigen::Map<const Vec> bias(params.data() + offsets[static_cast<std::size_t>(l)] +
                                         static_cast<std::ptrdiff_t>(rows) * cols,
                                     rows);
    EXPECT_TRUE((bias.array() == 0).all()) << "layer " << l;
  }
  EXPECT_TRUE((params.tail(4).array() == sentinel).all());

  // Deterministic in the stream: the same seed gives the same weights bit for bit, another
  // seed other weights.
  Vec again = Vec::Zero(mlp.param_count());
  Rng same = MakeRng(7, {});
  mlp.InitOrthogonal(again.data(), hidden_gain, output_gain, same);
  EXPECT_TRUE((again.array() == params.head(mlp.param_count()).array()).all());
  Vec other = Vec::Zero(mlp.param_count());
  Rng different = MakeRng(8, {});
  mlp.InitOrthogonal(other.data(), hidden_gain, output_gain, different);
  EXPECT_GT((other - again).cwiseAbs().maxCoeff(), 0.01);
}

}  // namespace
}  // namespace bb

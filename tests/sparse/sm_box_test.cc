// sm-box on the sparse track: soundness under random and worst-case noise at tiny, moderate and
// huge scales and with zero-width bounds, no allocation per step, and the same boxes as its dense
// adapter.
#include <gtest/gtest.h>

#include "bb/core/interval_box.h"
#include "bb/envs/scenario.h"
#include "bb/estimators/registry.h"
#include "bb/sparse/sparse_sm_box.h"
#include "sparse_test_support.h"
#include "support/alloc_counter.h"

namespace bb {
namespace {

using testing::CountMisses;
using testing::ScaledGrid;

struct SoundnessCase {
  BoxNoiseKind noise;
  double scale;
};

class SmBoxSoundnessTest : public ::testing::TestWithParam<SoundnessCase> {};

TEST_P(SmBoxSoundnessTest, MonteCarloZeroMisses) {
  const SoundnessCase c = GetParam();
  const SparseGrid grid = ScaledGrid(10, c.scale);
  SparseSmBox box(grid.model);
  const auto count = CountMisses(box, grid, c.noise, 20, 40, 7);
  EXPECT_EQ(count.misses, 0) << "max distance " << count.max_distance;
  EXPECT_EQ(count.inconsistent, 0);
  // The worst-case kinds put the truth on a face of its bound, so the sets are tight somewhere.
  if (c.noise != BoxNoiseKind::kUniform) {
    EXPECT_GT(count.max_distance, 0.5);
  }
}

INSTANTIATE_TEST_SUITE_P(NoiseAndScale, SmBoxSoundnessTest,
                         ::testing::Values(SoundnessCase{BoxNoiseKind::kUniform, 1.0},
                                           SoundnessCase{BoxNoiseKind::kBoundary, 1.0},
                                           SoundnessCase{BoxNoiseKind::kVertex, 1.0},
                                           SoundnessCase{BoxNoiseKind::kVertex, 1e-12},
                                           SoundnessCase{BoxNoiseKind::kVertex, 1e12},
                                           SoundnessCase{BoxNoiseKind::kUniform, 1e-300},
                                           SoundnessCase{BoxNoiseKind::kBoundary, 1e150}));

TEST(SmBoxTest, ZeroWidthNoiseStaysSound) {
  // No process or observation noise: measured nodes are known exactly after an update, the rest
  // follow A; a box with zero-width bounds must still contain the truth at every step.
  SparseGrid grid = MakeSparseGrid(
      RawParams{{"side", "8"}, {"process_scale", "0"}, {"obs_scale", "0"}, {"measured", "0.5"}});
  SparseSmBox box(grid.model);
  const auto count = CountMisses(box, grid, BoxNoiseKind::kVertex, 10, 30, 3);
  EXPECT_EQ(count.misses, 0) << "max distance " << count.max_distance;
  EXPECT_EQ(count.inconsistent, 0);
}

TEST(SmBoxTest, ZeroWidthInitialBoxStaysSound) {
  SparseGrid grid = MakeSparseGrid(RawParams{{"side", "6"}, {"initial_radius", "0"}});
  SparseSmBox box(grid.model);
  const auto count = CountMisses(box, grid, BoxNoiseKind::kVertex, 5, 20, 4);
  EXPECT_EQ(count.misses, 0) << "max distance " << count.max_distance;
}

TEST(SmBoxTest, AnalyticScalarCase) {
  // x+ = 0.5 x + 0.1 w, y = x + v, |v| <= 0.2, x_0 in [-1, 1]. Predict: [-0.6, 0.6]. Update
  // y = 0.5: [0.3, 0.7] meets it in [0.3, 0.6].
  SparseLinearModel model;
  model.A = Mat::Constant(1, 1, 0.5).sparseView();
  model.B.resize(1, 0);
  model.C = Mat::Identity(1, 1).sparseView();
  model.process_half_widths = Vec::Constant(1, 0.1);
  model.observation_half_widths = Vec::Constant(1, 0.2);
  model.initial_box = Box::Centered(Vec::Zero(1), Vec::Ones(1));
  SparseSmBox box(model);
  ASSERT_EQ(box.Predict(Vec(0)), StepStatus::kOk);
  EXPECT_NEAR(box.HalfWidths()(0), 0.6, 1e-14);
  EXPECT_GE(box.HalfWidths()(0), 0.6);
  ASSERT_EQ(box.Update(Vec::Constant(1, 0.5)), StepStatus::kOk);
  EXPECT_NEAR(box.Center()(0), 0.45, 1e-14);
  EXPECT_NEAR(box.HalfWidths()(0), 0.15, 1e-14);
  EXPECT_NEAR(box.Size(), 0.15 * 0.15, 1e-14);
  // y = 5 is 4.8 away from the box: inconsistent, and the box stays as it was.
  const Vec before = box.Center();
  EXPECT_EQ(box.Update(Vec::Constant(1, 5.0)), StepStatus::kInconsistent);
  EXPECT_EQ(box.Center(), before);
}

TEST(SmBoxTest, StepsDoNotAllocate) {
  const SparseGrid grid = ScaledGrid(20, 1.0);
  SparseSmBox box(grid.model);
  Vec y = Vec::Zero(grid.model.obs_dim());
  Vec u = Vec::Zero(1);
  Vec x = Vec::Zero(grid.model.state_dim());
  testing::AllocationScope scope;
  box.Reset(grid.model.initial_box);
  double sink = 0;
  for (int t = 0; t < 20; ++t) {
    if (t % 5 == 3) {
      box.UpdateMissing();
    } else {
      box.Update(y);
    }
    sink += box.NormalisedDistance(x) + box.Size();
    box.Predict(u);
  }
  EXPECT_EQ(scope.count(), 0);
  EXPECT_GE(sink, 0);
}

TEST(SmBoxTest, DenseAdapterHasTheSameBoxes) {
  // The dense sm-box on the dense sparse-grid: its ellipsoid is the min-trace ellipsoid of the
  // sparse sm-box's box at every step (same centre, shape (sum h) diag(h) up to the rounding-up
  // of the sum).
  const RawParams params = {{"side", "5"}};
  const auto scenario = MakeScenario("sparse-grid", params);
  const SparseGrid grid = MakeSparseGrid(params);
  const auto dense = BuiltinRegistry().Create("sm-box", scenario->model());
  SparseSmBox sparse(grid.model);
  // The dense one starts from the bounding box of its ellipsoid: the unit ball gives [-1, 1]^n.
  dense->Reset(Ellipsoid::Ball(Vec::Zero(25), 1.0));
  sparse.Reset(Box::Centered(Vec::Zero(25), Vec::Ones(25)));
  Rng rng = MakeRng(5, {1});
  Vec y(grid.model.obs_dim());
  Vec u(1);
  for (int t = 0; t < 15; ++t) {
    SampleBoxNoise(BoxNoiseKind::kUniform, grid.model.observation_half_widths, rng, y);
    y.array() += 0.1 * t;
    dense->Update(y);
    sparse.Update(y);
    const Vec& h = sparse.HalfWidths();
    EXPECT_LT((dense->belief().set.center() - sparse.Center()).cwiseAbs().maxCoeff(), 1e-12);
    const Vec expected = h.sum() * h;
    EXPECT_LT((dense->belief().set.shape().diagonal() - expected).cwiseAbs().maxCoeff(),
              1e-12 * expected.maxCoeff());
    grid.InputInto(t, u);
    dense->Predict(u);
    sparse.Predict(u);
  }
}

}  // namespace
}  // namespace bb

// The sparse track's trial loop: deterministic, sm-box never misses, kf-sparse near its level.
#include "bb/sparse/sparse_track.h"

#include <gtest/gtest.h>

#include "bb/envs/sparse_grid.h"

namespace bb {
namespace {

std::vector<SparseTrackResult> RunTrack(const SparseGrid& grid, BoxNoiseKind noise) {
  SparseTrackOptions options;
  options.trials = 3;
  options.steps = 25;
  options.seed = 4;
  options.noise = noise;
  options.params["kf-sparse"] = {{"window", "4"}};
  return RunSparseTrack(
      grid.model, [&](int t, Eigen::Ref<Vec> u) { grid.InputInto(t, u); }, {"sm-box", "kf-sparse"},
      BuiltinSparseRegistry(), options);
}

TEST(SparseTrackTest, DeterministicAndSound) {
  const SparseGrid grid = MakeSparseGrid(RawParams{{"side", "8"}, {"measured", "0.25"}});
  const auto first = RunTrack(grid, BoxNoiseKind::kVertex);
  const auto second = RunTrack(grid, BoxNoiseKind::kVertex);
  ASSERT_EQ(first.size(), 2U);
  for (std::size_t k = 0; k < first.size(); ++k) {
    EXPECT_EQ(first[k].misses, second[k].misses);
    EXPECT_EQ(first[k].max_distance, second[k].max_distance);
    EXPECT_EQ(first[k].mean_size, second[k].mean_size);
    EXPECT_EQ(first[k].steps, 75);
    EXPECT_EQ(first[k].state_dim, 64);
    EXPECT_EQ(first[k].nnz_a, 5 * 64 - 4 * 8);
    EXPECT_GT(first[k].ns_per_step, 0);
  }
  EXPECT_EQ(first[0].estimator, "sm-box");
  EXPECT_EQ(first[0].misses, 0);
  EXPECT_EQ(first[0].inconsistent, 0);
  EXPECT_GT(first[0].max_distance, 0.5);
  // Uniform noise is lighter than the Gaussian of kf-sparse's model: it should cover at its level.
  const auto uniform = RunTrack(grid, BoxNoiseKind::kUniform);
  EXPECT_LE(static_cast<double>(uniform[1].misses), 0.05 * static_cast<double>(uniform[1].steps));
  EXPECT_EQ(uniform[1].solver_failed, 0);
}

}  // namespace
}  // namespace bb

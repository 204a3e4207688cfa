// sparse-grid: the heat matrix, the sensors, the parameter checks and the dense catalog form.
#include "bb/envs/sparse_grid.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <set>

#include "bb/core/error.h"
#include "bb/envs/scenario.h"

namespace bb {
namespace {

TEST(SparseGridTest, HeatMatrixIsIMinusAlphaLaplacianWithAZeroBoundary) {
  const SparseGrid grid = MakeSparseGrid(RawParams{{"side", "7"}, {"alpha", "0.2"}});
  const int n = 49;
  const SparseLinearModel& m = grid.model;
  ASSERT_EQ(m.state_dim(), n);
  // 5 entries a row, less one per missing neighbour: 5 n - 4 side.
  EXPECT_EQ(m.A.nonZeros(), 5 * n - 4 * 7);
  const Mat a(m.A);
  EXPECT_TRUE(a.isApprox(a.transpose()));
  EXPECT_DOUBLE_EQ(a(24, 24), 1 - 4 * 0.2);
  EXPECT_DOUBLE_EQ(a(24, 23), 0.2);
  EXPECT_DOUBLE_EQ(a(24, 31), 0.2);
  EXPECT_DOUBLE_EQ(a(0, 0), 1 - 4 * 0.2);  // the corner keeps 4 on L's diagonal (Dirichlet)
  // Interior rows sum to 1 (heat is conserved away from the edge), edge rows lose heat.
  EXPECT_NEAR(a.row(24).sum(), 1.0, 1e-15);
  EXPECT_LT(a.row(0).sum(), 1.0);
  // Eigenvalues in (1 - 8 alpha, 1): stable.
  const Vec eig = Eigen::SelfAdjointEigenSolver<Mat>(a).eigenvalues();
  EXPECT_GT(eig.minCoeff(), 1 - 8 * 0.2);
  EXPECT_LT(eig.maxCoeff(), 1.0);
  // The heater at the centre node.
  EXPECT_EQ(m.B.nonZeros(), 1);
  EXPECT_EQ(Mat(m.B)(3 * 7 + 3, 0), 1.0);
}

TEST(SparseGridTest, SensorsRegularAndRandom) {
  const SparseGrid regular =
      MakeSparseGrid(RawParams{{"side", "10"}, {"measured", "0.25"}, {"placement", "regular"}});
  ASSERT_EQ(regular.sensors.size(), 25U);
  EXPECT_EQ(regular.sensors.front(), 2);  // floor(100 / 50)
  EXPECT_EQ(regular.sensors[1], 6);       // floor(3 * 100 / 50)
  EXPECT_EQ(regular.model.C.nonZeros(), 25);
  const Mat c(regular.model.C);
  for (int k = 0; k < 25; ++k) EXPECT_EQ(c(k, regular.sensors[k]), 1.0);

  const RawParams random = {{"side", "10"}, {"measured", "0.3"}, {"placement", "random"}};
  const SparseGrid r1 = MakeSparseGrid(random);
  const SparseGrid r2 = MakeSparseGrid(random);
  EXPECT_EQ(r1.sensors, r2.sensors);
  ASSERT_EQ(r1.sensors.size(), 30U);
  EXPECT_EQ(std::set<int>(r1.sensors.begin(), r1.sensors.end()).size(), 30U);
  EXPECT_TRUE(std::is_sorted(r1.sensors.begin(), r1.sensors.end()));
  RawParams other_seed = random;
  other_seed["seed"] = "2";
  EXPECT_NE(MakeSparseGrid(other_seed).sensors, r1.sensors);
  // At least one sensor, however small the fraction.
  EXPECT_EQ(MakeSparseGrid(RawParams{{"side", "3"}, {"measured", "0.001"}}).sensors.size(), 1U);
}

TEST(SparseGridTest, RejectsAnUnstableAlpha) {
  // Declared up to the largest double below 1/4: 1/4 itself is out of range.
  EXPECT_THROW(MakeSparseGrid(RawParams{{"alpha", "0.25"}}), InputError);
  EXPECT_NO_THROW(MakeSparseGrid(RawParams{{"alpha", "0.2499"}}));
}

TEST(SparseGridTest, DenseCatalogFormMatchesAndRefusesLargeGrids) {
  const RawParams params = {{"side", "6"}, {"input_amplitude", "2"}};
  const auto scenario = MakeScenario("sparse-grid", params);
  const SparseGrid grid = MakeSparseGrid(params);
  const LinearModel& dense = scenario->model().linear;
  EXPECT_EQ(dense.A, Mat(grid.model.A));
  EXPECT_EQ(dense.C, Mat(grid.model.C));
  EXPECT_TRUE(dense.process_noise.is_box());
  EXPECT_EQ(dense.process_noise.half_widths(), grid.model.process_half_widths);
  // The initial ellipsoid contains the initial box (its corners are on its boundary).
  const Vec corner = grid.model.initial_box.upper();
  EXPECT_LE(dense.initial_set.NormalizedDistance(corner), 1 + 1e-12);
  Vec u(1);
  for (int t = 0; t < 30; ++t) {
    grid.InputInto(t, u);
    EXPECT_EQ(u, scenario->Input(t));
  }
  // The dense form stops at side 32, and says where larger grids go.
  EXPECT_NO_THROW(MakeScenario("sparse-grid", {{"side", "32"}}));
  EXPECT_THROW(MakeScenario("sparse-grid", {{"side", "33"}}), InputError);
  bool points_to_the_sparse_track = false;
  for (const ScenarioInfo& info : Scenarios()) {
    if (info.name != "sparse-grid") continue;
    for (const ParamSpec& spec : info.params) {
      if (spec.name == "side") {
        points_to_the_sparse_track = spec.help.find("beliefbench sparse") != std::string::npos;
      }
    }
  }
  EXPECT_TRUE(points_to_the_sparse_track);
}

}  // namespace
}  // namespace bb

// The sparse registry: names, the unknown-name message, parameter checks.
#include "bb/sparse/sparse_registry.h"

#include <gtest/gtest.h>

#include "bb/core/error.h"
#include "bb/envs/sparse_grid.h"

namespace bb {
namespace {

TEST(SparseRegistryTest, NamesAndUnknownName) {
  const SparseRegistry& registry = BuiltinSparseRegistry();
  EXPECT_EQ(registry.names(), (std::vector<std::string>{"kf-sparse", "sm-box"}));
  EXPECT_EQ(registry.Info("sm-box").guarantee, Guarantee::kGuaranteed);
  EXPECT_EQ(registry.Info("kf-sparse").guarantee, Guarantee::kConfidence);
  try {
    registry.Info("kf");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "estimator: unknown sparse estimator 'kf' (valid: kf-sparse, sm-box)");
  }
}

TEST(SparseRegistryTest, CreateChecksParametersAndDuplicates) {
  const SparseGrid grid = MakeSparseGrid(RawParams{{"side", "3"}});
  const SparseRegistry& registry = BuiltinSparseRegistry();
  const auto kf = registry.Create("kf-sparse", grid.model, {{"window", "3"}});
  EXPECT_EQ(kf->state_dim(), 9);
  EXPECT_DOUBLE_EQ(kf->level(), 0.99);
  EXPECT_THROW(registry.Create("kf-sparse", grid.model, {{"window", "0"}}), InputError);
  EXPECT_THROW(registry.Create("sm-box", grid.model, {{"window", "3"}}), InputError);
  SparseRegistry mine;
  const SparseEstimatorInfo& info = registry.Info("sm-box");
  mine.Add(info);
  EXPECT_THROW(mine.Add(info), std::invalid_argument);
}

}  // namespace
}  // namespace bb

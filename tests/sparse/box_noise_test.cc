// The sparse track's box noise draws exactly what envs' generators draw on the same box.
#include "bb/sparse/box_noise.h"

#include <gtest/gtest.h>

#include "bb/core/error.h"
#include "bb/core/noise_bound.h"
#include "bb/envs/noise.h"

namespace bb {
namespace {

TEST(BoxNoiseTest, SameDrawsAsTheEnvsGenerators) {
  const Vec q = (Vec(7) << 0.1, 0.0, 2.0, 0.5, 1e-9, 3.0, 0.25).finished();
  const NoiseBound bound = NoiseBound::MakeBox(q);
  for (const std::string name : {"uniform", "boundary", "vertex"}) {
    const auto generator = MakeNoiseGenerator(name, {});
    const BoxNoiseKind kind = ParseBoxNoise(name, "--noise");
    EXPECT_EQ(ToString(kind), name);
    Rng a = MakeRng(3, {1});
    Rng b = MakeRng(3, {1});
    Vec ours(7);
    for (int t = 0; t < 50; ++t) {
      SampleBoxNoise(kind, q, a, ours);
      EXPECT_EQ(ours, generator->Sample(bound, t, b)) << name << " at " << t;
      EXPECT_LE(bound.Gauge(ours), 1.0);
    }
  }
}

TEST(BoxNoiseTest, InitialStateIsInTheBoxAndOnItsBoundaryForWorstCaseKinds) {
  const Vec centre = Vec::Constant(5, 2.0);
  const Vec half = Vec::Constant(5, 0.5);
  Rng rng = MakeRng(4, {1});
  Vec x(5);
  SampleInitialInBox(BoxNoiseKind::kVertex, centre, half, rng, x);
  EXPECT_DOUBLE_EQ((x - centre).cwiseAbs().minCoeff(), 0.5);
  SampleInitialInBox(BoxNoiseKind::kBoundary, centre, half, rng, x);
  EXPECT_DOUBLE_EQ((x - centre).cwiseAbs().maxCoeff(), 0.5);
  SampleInitialInBox(BoxNoiseKind::kUniform, centre, half, rng, x);
  EXPECT_LE((x - centre).cwiseAbs().maxCoeff(), 0.5);
}

TEST(BoxNoiseTest, UnknownKindNamesTheValidOnes) {
  try {
    ParseBoxNoise("bimodal", "--noise");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "--noise: unknown noise 'bimodal' for the sparse track (valid: uniform, "
                 "boundary, vertex)");
  }
}

}  // namespace
}  // namespace bb

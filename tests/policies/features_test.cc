// Feature maps against hand-computed values, their dimensions, and what they refuse.
#include "bb/policies/features.h"

#include <gtest/gtest.h>

#include <array>

#include "bb/core/error.h"
#include "support/alloc_counter.h"

namespace bb {
namespace {

Belief SetBelief() {
  Belief b;
  Mat p(3, 3);
  p << 4, 1, 0,  //
      1, 9, 2,   //
      0, 2, 1;
  b.set = Ellipsoid(Vec::Map(std::array<double, 3>{1, -2, 3}.data(), 3), p);
  return b;
}

TEST(FeatureMapTest, DimensionsFollowTheStateAndObservation) {
  EXPECT_EQ(FeatureMap::Dim(FeatureKind::kSet, 4, 7), 8);
  EXPECT_EQ(FeatureMap::Dim(FeatureKind::kGaussian, 4, 7), 8);
  EXPECT_EQ(FeatureMap::Dim(FeatureKind::kParticle, 3, 7), 6);
  EXPECT_EQ(FeatureMap::Dim(FeatureKind::kObservation, 4, 102), 102);
  EXPECT_EQ(FeatureMap(FeatureKind::kObservation, 2, 102).dim(), 102);
  EXPECT_THROW(FeatureMap(FeatureKind::kSet, 0, 2), std::invalid_argument);
}

TEST(FeatureMapTest, SetFeaturesAreTheCentreAndTheSemiAxesOfTheBoundingBox) {
  const Belief b = SetBelief();
  const FeatureMap map(FeatureKind::kSet, 3, 2);
  Vec out(6);
  map.Write(&b, nullptr, out);
  // [c, sqrt(diag P)] = [1, -2, 3, sqrt 4, sqrt 9, sqrt 1].
  Vec expected(6);
  expected << 1, -2, 3, 2, 3, 1;
  EXPECT_EQ(out, expected);
}

TEST(FeatureMapTest, GaussianAndParticleFeaturesReadTheMomentsNotTheSet) {
  Belief b = SetBelief();
  b.has_moments = true;
  b.mean = Vec::Map(std::array<double, 3>{0.5, 0.25, -1}.data(), 3);
  b.covariance = Mat::Zero(3, 3);
  b.covariance.diagonal() << 0.01, 16, 2.25;
  b.covariance(0, 1) = b.covariance(1, 0) = 0.3;
  Vec expected(6);
  expected << 0.5, 0.25, -1, 0.1, 4, 1.5;
  for (FeatureKind kind : {FeatureKind::kGaussian, FeatureKind::kParticle}) {
    Vec out(6);
    FeatureMap(kind, 3, 2).Write(&b, nullptr, out);
    EXPECT_EQ(out, expected) << ToString(kind);
  }
}

TEST(FeatureMapTest, RoundOffNegativeVarianceReadsAsZero) {
  Belief b;
  Mat p = Mat::Zero(2, 2);
  p(1, 1) = 1;
  b.set = Ellipsoid::Unchecked(Vec::Zero(2), p);
  b.set.mutable_shape()(0, 0) = -1e-18;
  Vec out(4);
  FeatureMap(FeatureKind::kSet, 2, 2).Write(&b, nullptr, out);
  EXPECT_EQ(out(2), 0.0);
  EXPECT_EQ(out(3), 1.0);
}

TEST(FeatureMapTest, ObservationFeaturesAreTheRawObservationOrZerosWhenMissing) {
  const FeatureMap map(FeatureKind::kObservation, 2, 5);
  Vec y(5);
  y << 1, 2, -3, 4, 5;
  Vec out = Vec::Constant(5, 7);
  map.Write(nullptr, &y, out);
  EXPECT_EQ(out, y);
  map.Write(nullptr, nullptr, out);
  EXPECT_EQ(out, Vec::Zero(5));
}

TEST(FeatureMapTest, WritingAllocatesNothing) {
  Belief b = SetBelief();
  b.has_moments = true;
  b.mean = Vec::Zero(3);
  b.covariance = Mat::Identity(3, 3);
  Vec y = Vec::Ones(4);
  Vec out_belief(6), out_obs(4);
  const FeatureMap set(FeatureKind::kSet, 3, 4), gauss(FeatureKind::kGaussian, 3, 4),
      obs(FeatureKind::kObservation, 3, 4);
  testing::AllocationScope scope;
  set.Write(&b, nullptr, out_belief);
  gauss.Write(&b, nullptr, out_belief);
  obs.Write(nullptr, &y, out_obs);
  obs.Write(nullptr, nullptr, out_obs);
  EXPECT_EQ(scope.count(), 0);
}

TEST(FeatureMapTest, BadInputIsRefused) {
  EXPECT_EQ(FeatureKindFromString("particle"), FeatureKind::kParticle);
  try {
    FeatureKindFromString("belif");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "features: unknown feature map 'belif' (valid: set, gaussian, particle, "
                 "observation)");
  }
  EXPECT_NO_THROW(FeatureMap(FeatureKind::kObservation, 2, 2).CheckSource(false, false));
  EXPECT_THROW(FeatureMap(FeatureKind::kSet, 2, 2).CheckSource(false, false), InputError);
  EXPECT_NO_THROW(FeatureMap(FeatureKind::kSet, 2, 2).CheckSource(true, false));
  EXPECT_THROW(FeatureMap(FeatureKind::kGaussian, 2, 2).CheckSource(true, false), InputError);
  EXPECT_NO_THROW(FeatureMap(FeatureKind::kParticle, 2, 2).CheckSource(true, true));
  // Programming errors: a missing belief, the wrong sizes.
  Vec out(4);
  EXPECT_THROW(FeatureMap(FeatureKind::kSet, 2, 2).Write(nullptr, nullptr, out),
               std::invalid_argument);
  Belief no_moments;
  no_moments.set = Ellipsoid(2);
  EXPECT_THROW(FeatureMap(FeatureKind::kGaussian, 2, 2).Write(&no_moments, nullptr, out),
               std::invalid_argument);
  Vec short_out(3);
  EXPECT_THROW(FeatureMap(FeatureKind::kSet, 2, 2).Write(&no_moments, nullptr, short_out),
               std::invalid_argument);
}

}  // namespace
}  // namespace bb

#include "bb/verify/step_record.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "bb/core/ellipsoid.h"

namespace bb {
namespace {

Belief UnitDiskAround(double cx, double cy) {
  Belief b;
  Vec c(2);
  c << cx, cy;
  b.set = Ellipsoid(c, Mat::Identity(2, 2));
  return b;
}

TEST(MakeRecord, InsideOnAndOutside) {
  const Belief b = UnitDiskAround(1.0, 0.0);
  Vec x(2);
  x << 1.5, 0.0;
  StepRecord r = MakeRecord(b, x, StepStatus::kOk, 123, 4);
  EXPECT_EQ(r.t, 4);
  EXPECT_EQ(r.nanoseconds, 123);
  EXPECT_NEAR(r.distance, 0.25, 1e-12);
  EXPECT_TRUE(r.contained);
  EXPECT_NEAR(r.squared_error, 0.25, 1e-12);
  EXPECT_DOUBLE_EQ(r.trace, 2.0);

  x << 2.0, 0.0;  // on the boundary: contained
  EXPECT_TRUE(MakeRecord(b, x, StepStatus::kOk, 0, 0).contained);
  x << 2.0 + 1e-6, 0.0;  // outside by far more than the tolerance
  r = MakeRecord(b, x, StepStatus::kInconsistent, 0, 0);
  EXPECT_FALSE(r.contained);
  EXPECT_EQ(r.status, StepStatus::kInconsistent);
}

TEST(MakeRecord, DegenerateSetOffItsRangeIsAMiss) {
  Belief b;
  Mat p = Mat::Zero(2, 2);
  p(0, 0) = 1.0;  // a segment along the first axis
  b.set = Ellipsoid(Vec::Zero(2), p);
  Vec x(2);
  x << 0.5, 0.1;
  const StepRecord r = MakeRecord(b, x, StepStatus::kOk, 0, 0);
  EXPECT_TRUE(std::isinf(r.distance));
  EXPECT_FALSE(r.contained);
}

TEST(MakeRecord, WithoutTruth) {
  const StepRecord r = MakeRecord(UnitDiskAround(0, 0), StepStatus::kOk, 9, 2);
  EXPECT_TRUE(std::isnan(r.distance));
  EXPECT_TRUE(std::isnan(r.squared_error));
  EXPECT_TRUE(r.contained);
}

TEST(MakeRecord, RejectsMismatchedTruth) {
  EXPECT_THROW(MakeRecord(UnitDiskAround(0, 0), Vec::Zero(3), StepStatus::kOk, 0, 0),
               std::invalid_argument);
}

TEST(MakeRecord, NonFiniteBeliefIsDivergedWhateverTheEstimatorSaid) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int broken = 0; broken < 3; ++broken) {
    Belief b = UnitDiskAround(0, 0);
    if (broken == 0) b.set.mutable_center()(0) = nan;
    if (broken == 1) b.set.mutable_shape()(1, 1) = nan;
    if (broken == 2) b.set.mutable_shape()(0, 0) = std::numeric_limits<double>::infinity();
    const StepRecord r = MakeRecord(b, Vec::Zero(2), StepStatus::kOk, 7, 3);
    EXPECT_EQ(r.status, StepStatus::kDiverged) << broken;
    EXPECT_FALSE(r.contained);
    EXPECT_FALSE(r.unresolved);
    EXPECT_TRUE(std::isnan(r.distance));
    EXPECT_TRUE(std::isnan(r.trace));
    EXPECT_TRUE(std::isnan(r.squared_error));
    EXPECT_EQ(r.nanoseconds, 7);
    const StepRecord no_truth = MakeRecord(b, StepStatus::kInconsistent, 0, 0);
    EXPECT_EQ(no_truth.status, StepStatus::kDiverged);
  }
}

TEST(MakeRecord, TakesTheThreeWayVerdict) {
  // Half-width 1e-4 at 1e20: the neighbouring double is within the resolution but the set is far
  // below it.
  Belief b;
  b.set = Ellipsoid(Vec::Constant(1, 1e20), Mat::Constant(1, 1, 1e-8));
  const StepRecord unresolved =
      MakeRecord(b, Vec::Constant(1, std::nextafter(1e20, 1e21)), StepStatus::kOk, 0, 0);
  EXPECT_FALSE(unresolved.contained);
  EXPECT_TRUE(unresolved.unresolved);
  const StepRecord miss = MakeRecord(b, Vec::Constant(1, 2e20), StepStatus::kOk, 0, 0);
  EXPECT_FALSE(miss.contained);
  EXPECT_FALSE(miss.unresolved);
  // A small set at 1e6 misses a truth 1.5 half-widths out (the old 1e-8 relative resolution,
  // 1e-2 here, contained it).
  b.set = Ellipsoid(Vec::Constant(1, 1e6), Mat::Constant(1, 1, 1e-8));
  EXPECT_FALSE(MakeRecord(b, Vec::Constant(1, 1e6 + 1.5e-4), StepStatus::kOk, 0, 0).contained);
}

}  // namespace
}  // namespace bb

#include "bb/verify/step_record.h"

#include <gtest/gtest.h>

#include <cmath>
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

}  // namespace
}  // namespace bb

// Triangular solves with a Cholesky factor, for the small p x p systems of the ellipsoidal
// intersector (intersection.h). Internal to bb_core.
#pragma once

#include "bb/core/linalg.h"

namespace bb::intersection_internal {

// X := L^-1 X for the lower-triangular L held in the lower triangle of `l` (small p x p systems:
// plain loops beat the blocked general-purpose kernels by far at these sizes).
void ForwardSubstitute(const Mat& l, Eigen::Ref<Mat> x);

// X := L^-T X.
void BackSubstituteTransposed(const Mat& l, Eigen::Ref<Mat> x);

}  // namespace bb::intersection_internal

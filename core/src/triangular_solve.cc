#include "triangular_solve.h"

namespace bb::intersection_internal {

void ForwardSubstitute(const Mat& l, Eigen::Ref<Mat> x) {
  const Eigen::Index p = l.rows();
  for (Eigen::Index j = 0; j < x.cols(); ++j) {
    for (Eigen::Index i = 0; i < p; ++i) {
      double sum = x(i, j);
      for (Eigen::Index k = 0; k < i; ++k) sum -= l(i, k) * x(k, j);
      x(i, j) = sum / l(i, i);
    }
  }
}

// X := L^-T X.
void BackSubstituteTransposed(const Mat& l, Eigen::Ref<Mat> x) {
  const Eigen::Index p = l.rows();
  for (Eigen::Index j = 0; j < x.cols(); ++j) {
    for (Eigen::Index i = p - 1; i >= 0; --i) {
      double sum = x(i, j);
      for (Eigen::Index k = i + 1; k < p; ++k) sum -= l(k, i) * x(k, j);
      x(i, j) = sum / l(i, i);
    }
  }
}

}  // namespace bb::intersection_internal

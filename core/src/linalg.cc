#include "bb/core/linalg.h"

#include <algorithm>

namespace bb {

bool AllFinite(const MatRef& m) { return m.allFinite(); }

bool IsSymmetric(const MatRef& m) {
  if (m.rows() != m.cols()) return false;
  if (m.size() == 0) return true;
  const double scale = std::max(1.0, m.cwiseAbs().maxCoeff());
  return (m - m.transpose()).cwiseAbs().maxCoeff() <= kSymmetryTol * scale;
}

bool IsSymmetricPsd(const MatRef& m) {
  if (!AllFinite(m) || !IsSymmetric(m)) return false;
  if (m.size() == 0) return true;
  const Mat sym = (m + m.transpose()) / 2;
  Eigen::SelfAdjointEigenSolver<Mat> eig(sym, Eigen::EigenvaluesOnly);
  if (eig.info() != Eigen::Success) return false;
  const double largest = eig.eigenvalues().cwiseAbs().maxCoeff();
  return eig.eigenvalues().minCoeff() >= -kPsdTol * std::max(1.0, largest);
}

void Symmetrize(Eigen::Ref<Mat> m) {
  const Eigen::Index n = m.rows();
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = i + 1; j < n; ++j) {
      const double mean = (m(i, j) + m(j, i)) / 2;
      m(i, j) = mean;
      m(j, i) = mean;
    }
  }
}

}  // namespace bb

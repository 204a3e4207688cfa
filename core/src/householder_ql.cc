#include "householder_ql.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "bb/core/symmetric_eigen.h"

namespace bb::intersection_internal {

bool SymmetricEigen(Eigen::Ref<Mat> v, Eigen::Ref<Vec> d, Eigen::Ref<Vec> e) {
  const int n = static_cast<int>(v.rows());
  if (n == 0) return true;
  if (n == 1) {
    d(0) = v(0, 0);
    v(0, 0) = 1;
    return std::isfinite(d(0));
  }
  if (n == 2) {
    const double a11 = v(0, 0), a12 = v(1, 0), a22 = v(1, 1);
    return SymmetricEigen2x2(a11, a12, a22, d, v);
  }
  // tred2.
  for (int j = 0; j < n; ++j) d(j) = v(n - 1, j);
  for (int i = n - 1; i > 0; --i) {
    double scale = 0;
    double h = 0;
    for (int k = 0; k < i; ++k) scale += std::abs(d(k));
    if (scale == 0) {
      e(i) = d(i - 1);
      for (int j = 0; j < i; ++j) {
        d(j) = v(i - 1, j);
        v(i, j) = 0;
        v(j, i) = 0;
      }
    } else {
      for (int k = 0; k < i; ++k) {
        d(k) /= scale;
        h += d(k) * d(k);
      }
      double f = d(i - 1);
      double g = std::sqrt(h);
      if (f > 0) g = -g;
      e(i) = scale * g;
      h -= f * g;
      d(i - 1) = f - g;
      for (int j = 0; j < i; ++j) e(j) = 0;
      for (int j = 0; j < i; ++j) {
        f = d(j);
        v(j, i) = f;
        g = e(j) + v(j, j) * f;
        for (int k = j + 1; k <= i - 1; ++k) {
          g += v(k, j) * d(k);
          e(k) += v(k, j) * f;
        }
        e(j) = g;
      }
      f = 0;
      for (int j = 0; j < i; ++j) {
        e(j) /= h;
        f += e(j) * d(j);
      }
      const double hh = f / (h + h);
      for (int j = 0; j < i; ++j) e(j) -= hh * d(j);
      for (int j = 0; j < i; ++j) {
        f = d(j);
        g = e(j);
        for (int k = j; k <= i - 1; ++k) v(k, j) -= (f * e(k) + g * d(k));
        d(j) = v(i - 1, j);
        v(i, j) = 0;
      }
    }
    d(i) = h;
  }
  for (int i = 0; i < n - 1; ++i) {
    v(n - 1, i) = v(i, i);
    v(i, i) = 1;
    const double h = d(i + 1);
    if (h != 0) {
      for (int k = 0; k <= i; ++k) d(k) = v(k, i + 1) / h;
      for (int j = 0; j <= i; ++j) {
        double g = 0;
        for (int k = 0; k <= i; ++k) g += v(k, i + 1) * v(k, j);
        for (int k = 0; k <= i; ++k) v(k, j) -= g * d(k);
      }
    }
    for (int k = 0; k <= i; ++k) v(k, i + 1) = 0;
  }
  for (int j = 0; j < n; ++j) {
    d(j) = v(n - 1, j);
    v(n - 1, j) = 0;
  }
  v(n - 1, n - 1) = 1;
  e(0) = 0;

  // tql2.
  for (int i = 1; i < n; ++i) e(i - 1) = e(i);
  e(n - 1) = 0;
  double f = 0;
  double tst1 = 0;
  const double eps = std::numeric_limits<double>::epsilon();
  for (int l = 0; l < n; ++l) {
    tst1 = std::max(tst1, std::abs(d(l)) + std::abs(e(l)));
    int m = l;
    while (m < n) {
      if (std::abs(e(m)) <= eps * tst1) break;
      ++m;
    }
    if (m == n) m = n - 1;  // e(n - 1) = 0, so this only guards the index
    if (m > l) {
      int iter = 0;
      do {
        if (++iter > 60) return false;
        double g = d(l);
        double p = (d(l + 1) - g) / (2 * e(l));
        double r = std::hypot(p, 1.0);
        if (p < 0) r = -r;
        d(l) = e(l) / (p + r);
        d(l + 1) = e(l) * (p + r);
        const double dl1 = d(l + 1);
        double h = g - d(l);
        for (int i = l + 2; i < n; ++i) d(i) -= h;
        f += h;
        p = d(m);
        double c = 1;
        double c2 = c;
        double c3 = c;
        const double el1 = e(l + 1);
        double s = 0;
        double s2 = 0;
        for (int i = m - 1; i >= l; --i) {
          c3 = c2;
          c2 = c;
          s2 = s;
          g = c * e(i);
          h = c * p;
          r = std::hypot(p, e(i));
          e(i + 1) = s * r;
          s = e(i) / r;
          c = p / r;
          p = c * d(i) - s * g;
          d(i + 1) = h + s * (c * g + s * d(i));
          auto col_i = v.col(i);
          auto col_next = v.col(i + 1);
          for (int k = 0; k < n; ++k) {
            h = col_next(k);
            col_next(k) = s * col_i(k) + c * h;
            col_i(k) = c * col_i(k) - s * h;
          }
        }
        p = -s * s2 * c3 * el1 * e(l) / dl1;
        e(l) = s * p;
        d(l) = c * p;
      } while (std::abs(e(l)) > eps * tst1);
    }
    d(l) += f;
    e(l) = 0;
  }
  return d.allFinite() && v.allFinite();
}

}  // namespace bb::intersection_internal

// Test helpers shared by the strip and ellipsoidal intersector tests: the direct matrix
// formulas of the intersection family (the reference the O(p) formulas are checked against), a
// log-determinant, a grid over lambda and random strip problems with a known common point.
#pragma once

#include <cmath>
#include <limits>
#include <vector>

#include "bb/core/linalg.h"
#include "bb/core/random.h"
#include "core/set_sampling.h"

namespace bb::testing {

// The direct matrix formulas of derivations.md §2, independent of the implementation:
// W = S / (1 - l) + R / l, K = P C^T W^-1 / (1 - l), c+ = c + K d, sigma2 = 1 - d^T W^-1 d,
// P+ = sigma2 (I - K C) P / (1 - l). In 1-D the shape is evaluated in the equivalent information
// form P+ = sigma2 / ((1 - l) / P + l C^2 / R), which has no cancellation and stays exact as
// l -> 1 (where 1-D optima live). `buggy` scales by (1 - l) instead of 1 / (1 - l), the slip of
// the toolbox strip intersection that derivations.md §2 warns about: (1 - l)^2 times the correct
// shape. Scalar = long double gives a reference with three more digits (for checking the O(p)
// formulas, whose own error is below that of the double-precision direct formulas).
template <typename Scalar>
struct MemberT {
  using V = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using M = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  V center;
  M shape;
  Scalar sigma2 = 0;
};
using Member = MemberT<double>;

template <typename Scalar = double>
MemberT<Scalar> DirectMember(const Vec& c_in, const Mat& p_in, const Mat& cm_in, const Vec& y_in,
                             const Mat& r_in, double lambda_in, bool buggy = false,
                             bool completing_square = false) {
  using V = typename MemberT<Scalar>::V;
  using M = typename MemberT<Scalar>::M;
  const V c = c_in.cast<Scalar>(), y = y_in.cast<Scalar>();
  const M p = p_in.cast<Scalar>(), cm = cm_in.cast<Scalar>(), r = r_in.cast<Scalar>();
  const Scalar lambda = lambda_in;
  const int n = static_cast<int>(c.size());
  const V d = y - cm * c;
  const M s = cm * p * cm.transpose();
  const M w = s / (1 - lambda) + r / lambda;
  const M w_inv = w.ldlt().solve(M::Identity(w.rows(), w.cols()));
  const M k = p * cm.transpose() * w_inv / (1 - lambda);
  MemberT<Scalar> m;
  m.center = c + k * d;
  m.sigma2 = 1 - d.dot(w_inv * d);
  const Eigen::LLT<M> p_llt(p);
  if (completing_square && p_llt.info() == Eigen::Success) {
    // The family set before completing the square: q(x) = (1 - l)(x - c)^T P^-1 (x - c) +
    // l (y - C x)^T R^-1 (y - C x) <= 1, i.e. E(x*, (1 - q(x*)) M^-1) with M = (1 - l) P^-1 +
    // l C^T R^-1 C and x* its minimiser. q(x*) is a sum of squares and first-order insensitive
    // to an error in x*, so this stays accurate where W = S / (1 - l) + R / l is nearly singular.
    const M p_inv = p_llt.solve(M::Identity(n, n));
    const M r_inv = r.ldlt().solve(M::Identity(r.rows(), r.cols()));
    const M info = (1 - lambda) * p_inv + lambda * cm.transpose() * r_inv * cm;
    const Eigen::LDLT<M> info_ldlt(info);
    const V x_star =
        info_ldlt.solve((1 - lambda) * p_inv * c + lambda * cm.transpose() * r_inv * y);
    const V dx = x_star - c, dy = y - cm * x_star;
    m.center = x_star;
    m.sigma2 = 1 - ((1 - lambda) * dx.dot(p_inv * dx) + lambda * dy.dot(r_inv * dy));
    m.shape = m.sigma2 * info_ldlt.solve(M::Identity(n, n));
  } else if (n == 1 && p(0, 0) > 0) {
    const Scalar info =
        (1 - lambda) / p(0, 0) + lambda * (cm.transpose() * r.ldlt().solve(cm))(0, 0);
    m.shape = M::Constant(1, 1, m.sigma2 / info);
  } else {
    m.shape = m.sigma2 / (1 - lambda) * (M::Identity(n, n) - k * cm) * p;
  }
  if (buggy) m.shape *= (1 - lambda) * (1 - lambda);
  m.shape = (m.shape + m.shape.transpose()) / 2;
  return m;
}

// log det of a positive definite matrix; NaN when it is not numerically positive definite.
inline double LogDet(const Mat& p) {
  Eigen::LDLT<Mat> ldlt(p);
  if (!(ldlt.vectorD().minCoeff() > 0)) return std::nan("");
  return ldlt.vectorD().array().log().sum();
}

// lambda = 1 / (1 + e^-u) for u on a uniform grid over [-30, u_max] (dense near 0 and near 1).
// For a definite P in n >= 2 dimensions both objectives grow without bound as lambda -> 1, and
// the information form loses its accuracy there (((1 - l) P^-1 + ...) nearly singular), so scans
// stop at u_max = 15 (1 - lambda = 3e-7) unless n = 1 (a scalar, exact to the end).
inline std::vector<double> LambdaGrid(int points, double u_max = 15) {
  std::vector<double> out;
  for (int i = 0; i < points; ++i) {
    const double u = -30 + (u_max + 30) * i / (points - 1);
    out.push_back(1 / (1 + std::exp(-u)));
  }
  return out;
}

// A random strip problem whose intersection contains a known point c + F z_true.
struct StripCase {
  FactoredSet prior;
  Vec a;
  double y = 0;
  double r = 0;
  Vec z_true;
};

inline StripCase RandomStripCase(Rng& rng, int n, ShapeKind kind, double scale, bool allow_exact) {
  StripCase sc;
  sc.prior = RandomSet(rng, n, kind, scale);
  sc.a = testing::RandomGaussian(rng, n, 1) * std::pow(10.0, Uniform(rng, -2, 2));
  const int k = static_cast<int>(sc.prior.factor.cols());
  // Sometimes measure a direction in which E is flat (S = 0).
  if (k < n && Uniform(rng, 0, 1) < 0.2) {
    Eigen::JacobiSVD<Mat> svd(sc.prior.factor.cols() > 0 ? sc.prior.factor : Mat::Zero(n, 1),
                              Eigen::ComputeFullU);
    sc.a = svd.matrixU().col(n - 1);
  }
  sc.z_true =
      k == 0 ? Vec() : (Uniform(rng, 0, 1) < 0.5 ? UniformOnSphere(rng, k) : UniformInBall(rng, k));
  const Vec x_true = sc.prior.center + (k == 0 ? Vec::Zero(n) : Vec(sc.prior.factor * sc.z_true));
  const double extent = std::sqrt(std::max(0.0, sc.a.dot(sc.prior.shape() * sc.a)));
  const double a_scale = sc.a.norm() * scale;
  sc.r = (extent + a_scale) * std::pow(10.0, Uniform(rng, -4, 0.3));
  if (allow_exact && Uniform(rng, 0, 1) < 0.1) sc.r = 0;
  const double u = Uniform(rng, 0, 1);
  const double v = u < 0.3 ? sc.r : u < 0.6 ? -sc.r : Uniform(rng, -sc.r, sc.r);
  sc.y = sc.a.dot(x_true) + v;
  return sc;
}

}  // namespace bb::testing

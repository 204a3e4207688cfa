// StripIntersector and IntersectStrip (intersection.h).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "bb/core/intersection.h"
#include "intersection_tolerances.h"
#include "polynomial_roots.h"

namespace bb {
namespace {

using namespace intersection_internal;  // NOLINT(google-build-using-namespace): internal helpers

constexpr double kInf = std::numeric_limits<double>::infinity();

// Scalar description of one strip update (see the class comment in intersection.h).
struct StripProblem {
  double rho = 0;    // r^2 / S
  double delta = 0;  // (d^2 - r^2) / S
  double m = 0;      // 1 - kappa = (tr P - |g|^2 / S) / tr P, in [0, 1]; 0 = rank one
  int n = 1;
};

// s = t / (1 + t) (the share of g g^T / S that is removed) and w = 1 - s = 1 / (1 + t), both
// accurate for every t in [0, inf].
void Shares(double t, double& s, double& w) {
  if (t == kInf) {
    s = 1;
    w = 0;
    return;
  }
  s = t / (1 + t);
  w = 1 / (1 + t);
}

// k(t) = A(t) / (1 + t), the factor sigma2 / (1 - lambda) of P+.
double StripScale(const StripProblem& sp, double t) {
  double s = 0, w = 0;
  Shares(t, s, w);
  return sp.rho * t * s + (1 - sp.delta) * s + w;
}

// Trace ratio tr P+ / tr P, or the log-determinant ratio, at t.
double StripObjective(const StripProblem& sp, double t, SetCriterion criterion) {
  if (t == 0) return criterion == SetCriterion::kMinTrace ? 1.0 : 0.0;
  double s = 0, w = 0;
  Shares(t, s, w);
  const double k = StripScale(sp, t);
  if (!(k > 0)) return kInf;
  if (criterion == SetCriterion::kMinTrace) return k * (sp.m * s + w);
  return w > 0 ? sp.n * std::log(k) + std::log(w) : kInf;
}

// The optimal t (0 = no update), for P not rank one (m > 0).
double StripOptimum(const StripProblem& sp, SetCriterion criterion) {
  double t = 0;
  if (criterion == SetCriterion::kMinTrace) {
    // Numerator of d/dt [A B / (1 + t)^2]: (A'B + AB')(1 + t) - 2AB.
    const double m = sp.m;
    const double c3 = sp.rho * m;
    const double c2 = 3 * sp.rho * m;
    const double c1 = 2 * sp.rho + (1 - sp.delta) * (2 * m - 1) - m;
    const double c0 = -(1 - m + sp.delta);
    // c2 = 3 c3: LastSignChange starts Newton from the closed form of the shifted cubic.
    t = LastSignChange(c3, c2, c1, c0, /*shifted_depressed=*/true);
  } else {
    // n A'(1 + t) - (n + 1) A = 0.
    const double n = sp.n;
    t = LastSignChangeQuadratic((n - 1) * sp.rho, 2 * n * sp.rho - 1 + sp.delta,
                                -(1 + n * sp.delta));
  }
  if (!(t > 0) || t == kInf) return 0;
  // Strict improvement beyond the round-off of the objective (a ratio, or a log-ratio).
  return StripObjective(sp, t, criterion) < StripObjective(sp, 0, criterion) - 1e-15 ? t : 0.0;
}

}  // namespace

template <int N>
StripIntersectorT<N>::StripIntersectorT(int n) {
  if (n < 0) throw std::invalid_argument("StripIntersector: negative dimension");
  if (N != Eigen::Dynamic && n != N) {
    throw std::invalid_argument(
        fmt::format("StripIntersector: n = {} for the fixed-size instance of n = {}", n, N));
  }
  g_.resize(n);
  h_.resize(n);
}

template <int N>
IntersectionStep StripIntersectorT<N>::Intersect(Eigen::Ref<VecN> center, Eigen::Ref<MatN> shape,
                                                 const Eigen::Ref<const VecN>& a, double y,
                                                 double half_width, SetCriterion criterion) {
  const Eigen::Index n = g_.size();
  if (center.size() != n || shape.rows() != n || shape.cols() != n || a.size() != n) {
    throw std::invalid_argument(
        fmt::format("StripIntersector::Intersect: sizes center {}, shape {} x {}, a {} for n = {}",
                    center.size(), shape.rows(), shape.cols(), a.size(), n));
  }
  if (!(half_width >= 0)) {
    throw std::invalid_argument(
        fmt::format("StripIntersector::Intersect: half-width {} is not >= 0", half_width));
  }
  if constexpr (N != Eigen::Dynamic) {
    // The fixed-size instance on packed storage (every estimator's own belief): views with
    // compile-time strides let the compiler unroll and vectorise the O(n^2) passes.
    if (shape.outerStride() == N) {
      Eigen::Map<VecN> packed_center(center.data());
      Eigen::Map<MatN> packed_shape(shape.data());
      return Solve(packed_center, packed_shape, a, y, half_width, criterion);
    }
  }
  return Solve(center, shape, a, y, half_width, criterion);
}

template <int N>
template <typename Center, typename Shape>
IntersectionStep StripIntersectorT<N>::Solve(Center& center, Shape& shape,
                                             const Eigen::Ref<const VecN>& a, double y,
                                             double half_width, SetCriterion criterion) {
  const Eigen::Index n = g_.size();
  IntersectionStep step;
  g_.noalias() = shape * a;
  const double s_raw = a.dot(g_);
  const double trace = shape.trace();
  const double g_sq = g_.squaredNorm();
  double abs_ac = 0;
  for (Eigen::Index i = 0; i < n; ++i) abs_ac += std::abs(a(i) * center(i));
  const double d = y - a.dot(center);
  if (!std::isfinite(s_raw) || !std::isfinite(trace) || !std::isfinite(g_sq) || !std::isfinite(d) ||
      !std::isfinite(abs_ac) || !std::isfinite(half_width)) {
    step.status = IntersectionStatus::kNonFinite;
    return step;
  }
  const double s = std::max(0.0, s_raw);
  const double sqrt_s = std::sqrt(s);
  const double ds = kFlatRoundoff * a.squaredNorm() * std::max(0.0, trace);
  const double flat_slack = ds > 0 ? ds / (std::sqrt(s + ds) + sqrt_s) : 0.0;
  const double r_base = half_width + kRelSlack * (half_width + std::abs(y) + abs_ac + sqrt_s);
  const double abs_d = std::abs(d);
  if (abs_d > sqrt_s + r_base + flat_slack) {
    step.status = IntersectionStatus::kEmpty;
    return step;
  }
  // The strip contains E, or E is (negligibly) thin along a: E is the best bound.
  if (abs_d + sqrt_s <= r_base || sqrt_s < kThinRatio * r_base || !(trace > 0)) return step;
  // Tangent within the round-off of sqrt(S): the strip is enlarged just enough (a superset).
  const double r = std::max(r_base, abs_d - sqrt_s + kRelSlack * (sqrt_s + r_base));

  StripProblem sp;
  sp.n = static_cast<int>(n);
  sp.rho = (r / sqrt_s) * (r / sqrt_s);
  sp.delta = ((abs_d - r) / sqrt_s) * ((abs_d + r) / sqrt_s);
  sp.m = std::clamp((trace - g_sq / s) / trace, 0.0, 1.0);
  if (sp.m <= kRankOneTol || n == 1) {
    // E is the segment c + tau u, |tau| <= 1, u = g / sqrt(S) (P = u u^T, a^T u = sqrt(S)); the
    // strip keeps |tau sqrt(S) - d| <= r: an exact sub-segment. Non-empty by the test above.
    const double tau_lo = std::max(-1.0, (d - r) / sqrt_s);
    const double tau_hi = std::min(1.0, (d + r) / sqrt_s);
    const double half = std::max(0.0, 0.5 * (tau_hi - tau_lo));
    if (!(half < 1)) return step;
    const double mid = 0.5 * (tau_lo + tau_hi);
    center.noalias() += (mid / sqrt_s) * g_;
    const double factor = half * half / s;
    for (Eigen::Index j = 0; j < n; ++j) {
      for (Eigen::Index i = 0; i < n; ++i) shape(i, j) = factor * (g_(i) * g_(j));
    }
    if (!center.allFinite() || !shape.allFinite()) {
      step.status = IntersectionStatus::kNonFinite;
      return step;
    }
    step.status = IntersectionStatus::kUpdated;
    step.exact = true;
    return step;
  }
  const double t = StripOptimum(sp, criterion);
  if (!(t > 0) || t == kInf) return step;

  double share = 0, w = 0;
  Shares(t, share, w);
  const double beta = share / s;
  const double gain = beta * d;
  center.noalias() += gain * g_;
  {
    const double k = StripScale(sp, t);
    // Gershgorin bound of the entry round-off, from the prior diagonal.
    const double sqrt_beta = std::sqrt(beta);
    double sum_h = 0, sum_f = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      h_(i) = std::sqrt(std::max(0.0, shape(i, i)));
      sum_h += h_(i);
      sum_f += std::abs(g_(i)) * sqrt_beta;
    }
    for (Eigen::Index j = 0; j < n; ++j) {
      for (Eigen::Index i = 0; i < n; ++i) {
        shape(i, j) = k * (shape(i, j) - beta * (g_(i) * g_(j)));
      }
    }
    for (Eigen::Index i = 0; i < n; ++i) {
      shape(i, i) += k * kShapeRoundoff * (h_(i) * sum_h + std::abs(g_(i)) * sqrt_beta * sum_f);
    }
  }
  if (!center.allFinite() || !shape.allFinite()) {
    step.status = IntersectionStatus::kNonFinite;
    return step;
  }
  step.status = IntersectionStatus::kUpdated;
  const double q = t * sp.rho;
  step.lambda = q / (1 + q);
  return step;
}

template class StripIntersectorT<Eigen::Dynamic>;
template class StripIntersectorT<2>;
template class StripIntersectorT<3>;
template class StripIntersectorT<4>;
template class StripIntersectorT<6>;

IntersectionResult IntersectStrip(const Ellipsoid& set, const VecRef& a, double y,
                                  double half_width, SetCriterion criterion) {
  IntersectionResult result;
  Vec center = set.center();
  Mat shape = set.shape();
  StripIntersector strip(set.dim());
  const IntersectionStep step = strip.Intersect(center, shape, a, y, half_width, criterion);
  result.empty = step.status == IntersectionStatus::kEmpty;
  result.lambda = step.lambda;
  result.exact = step.exact;
  if (step.status == IntersectionStatus::kNonFinite) {
    throw std::invalid_argument("IntersectStrip: non-finite input");
  }
  result.set = step.status == IntersectionStatus::kUpdated
                   ? Ellipsoid::Unchecked(std::move(center), std::move(shape))
                   : set;
  return result;
}

}  // namespace bb

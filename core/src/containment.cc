#include "bb/core/containment.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

namespace bb {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Above this reciprocal condition number (LLT estimate, accurate within a small factor) the shape
// is comfortably full rank (l_min / l_max >> kRankTol), so the Cholesky path gives the same answer
// as the eigendecomposition, for O(n^3 / 3) instead of ~9 n^3.
constexpr double kCholeskyRcond = 1e-8;

// Bisection on the secular equation stops when the bracket cannot shrink any more (adjacent
// doubles): from [0, hi] that takes at most ~1100 halvings. The cap only guards the loop.
constexpr int kMaxBisections = 2200;

// The offset and the shape divided by a common scale s (and r with them): every entry of the
// offset and every diagonal entry of the shape is then at most 1 in magnitude, so products,
// squares and the factorisations below cannot overflow, and the largest of them is ~1, so nothing
// relevant underflows either. Distances are invariant under the scaling.
struct ScaledProblem {
  Vec offset;               // (x - c) / s
  Mat shape;                // P / s^2
  double resolution = 0;    // r / s
  bool coincident = false;  // x == c and P == 0 (s = 0): the point set containing x
};

ScaledProblem Scale(const Ellipsoid& set, const VecRef& x) {
  ScaledProblem out;
  // x - c can overflow for finite x and c of opposite signs near the largest double: then the
  // problem is halved first (offset / 2, shape / 4), which changes no distance.
  double half = 1;
  out.offset = x - set.center();
  if (!out.offset.allFinite()) {
    half = 0.5;
    out.offset = 0.5 * x - 0.5 * set.center();
  }
  const double max_diagonal = std::max(0.0, set.shape().diagonal().maxCoeff());
  const double s = std::max(out.offset.lpNorm<Eigen::Infinity>(), half * std::sqrt(max_diagonal));
  if (s == 0) {
    out.coincident = true;
    return out;
  }
  out.offset /= s;
  // (P / s) / s rather than P / s^2: s^2 may overflow or underflow where neither quotient does.
  out.shape = (set.shape() / s) / s;
  if (half != 1) out.shape *= half * half;
  out.resolution = half * (PositionResolution(set.center(), x) / s);
  return out;
}

// The eigendecomposition of the scaled shape with the rank tolerance applied: eigenvalues at or
// below kRankTol l_max (round-off negatives included) are raised to that cut, which is 0 for a
// zero shape (a point).
struct EigenForm {
  Vec lambda;    // effective eigenvalues, >= 0
  Vec z;         // V^T offset
  bool flat{};   // some direction had an eigenvalue at or below the cut
  double cut{};  // kRankTol l_max
  bool ok{};
};

EigenForm Decompose(const ScaledProblem& p) {
  EigenForm form;
  Eigen::SelfAdjointEigenSolver<Mat> eig(p.shape);
  if (eig.info() != Eigen::Success) return form;
  form.ok = true;
  form.lambda = eig.eigenvalues();
  form.cut = kRankTol * std::max(0.0, form.lambda.maxCoeff());
  for (Eigen::Index i = 0; i < form.lambda.size(); ++i) {
    if (!(form.lambda(i) > form.cut && form.lambda(i) > 0)) {
      form.lambda(i) = form.cut;
      form.flat = true;
    }
  }
  form.z = eig.eigenvectors().transpose() * p.offset;
  return form;
}

// The plain distance from the eigen form: the range part z_i^2 / l_i plus the flat part
// |z_off|^2 / cut, +infinity when the flat part alone exceeds 1 (or the cut is 0).
double EigenDistance(const EigenForm& form) {
  double distance = 0;
  Vec off = Vec::Zero(form.z.size());
  for (Eigen::Index i = 0; i < form.z.size(); ++i) {
    if (form.lambda(i) > form.cut) {  // flat directions were raised to the cut exactly
      distance += form.z(i) * form.z(i) / form.lambda(i);
    } else {
      off(i) = form.z(i);
    }
  }
  const double off_range = off.stableNorm();
  if (off_range == 0) return distance;
  if (form.cut == 0) return kInf;
  const double ratio_sq = (off_range * off_range) / form.cut;
  return ratio_sq > 1 ? kInf : distance + ratio_sq;
}

// Whether the Euclidean distance from z to E(0, diag(w)) is at most r, w_i >= 0 the widened
// effective eigenvalues (0: a flat direction without extent, whose component counts in full).
// The nearest point is y_i = w_i z_i / (w_i + mu) with mu >= 0 the root of the secular equation
// phi(mu) = sum w_i z_i^2 / (w_i + mu)^2 = 1 (mu = 0 when the range part of z is already inside).
// phi decreases and the distance D(mu) = |z - y(mu)| increases in mu, so a bracket
// phi(lo) >= 1 >= phi(hi) gives D(lo) <= D* <= D(hi): bisection stops as soon as the bracket
// decides the comparison with r, or when it cannot shrink any more (then D at its midpoint does).
bool WithinDistance(const VecRef& z, const VecRef& w, double r) {
  double inside = 0, fixed_sq = 0, z_range_sq = 0, w_max = 0;
  for (Eigen::Index i = 0; i < z.size(); ++i) {
    if (w(i) > 0) {
      inside += z(i) * z(i) / w(i);
      z_range_sq += z(i) * z(i);
      w_max = std::max(w_max, w(i));
    } else {
      fixed_sq += z(i) * z(i);
    }
  }
  const double r_sq = r * r;
  if (inside <= 1) return fixed_sq <= r_sq;
  auto phi = [&](double mu) {
    double sum = 0;
    for (Eigen::Index i = 0; i < z.size(); ++i) {
      if (w(i) > 0) {
        const double q = z(i) / (w(i) + mu);
        sum += w(i) * q * q;
      }
    }
    return sum;
  };
  auto distance_sq = [&](double mu) {
    double sum = fixed_sq;
    for (Eigen::Index i = 0; i < z.size(); ++i) {
      if (w(i) > 0) {
        const double q = mu * z(i) / (w(i) + mu);
        sum += q * q;
      }
    }
    return sum;
  };
  // phi(mu) <= w_max |z|^2 / mu^2, so mu = sqrt(w_max) |z| gives phi <= 1 (doubled if round-off
  // says otherwise).
  double lo = 0;
  double hi = std::sqrt(w_max) * std::sqrt(z_range_sq);
  for (int i = 0; i < 64 && phi(hi) > 1; ++i) hi *= 2;
  for (int i = 0; i < kMaxBisections; ++i) {
    if (distance_sq(hi) <= r_sq) return true;
    if (distance_sq(lo) > r_sq) return false;
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    (phi(mid) >= 1 ? lo : hi) = mid;
  }
  return distance_sq(0.5 * (lo + hi)) <= r_sq;
}

// A point inside the widened set or within r of it: contained when the set is resolvable (its
// largest semi-axis clearly above r), unresolved otherwise. Below the resolution the computed
// offset is mostly the rounding of where the set and the truth are, so even a point that came out
// inside proves nothing (a Kalman filter whose 1e-4 set sits at 1e20 has c = y = x exactly).
Containment Resolvability(const ScaledProblem& p, const EigenForm* form) {
  const double widen = 1 + kContainmentTol;
  const double threshold = kResolvableRatio * p.resolution;
  // max diag P <= l_max: a cheap lower bound first.
  const double max_diagonal = std::max(0.0, p.shape.diagonal().maxCoeff());
  if (std::sqrt(widen * max_diagonal) > threshold) return Containment::kContained;
  double l_max = 0;
  if (form != nullptr) {
    l_max = form->lambda.maxCoeff();
  } else {
    Eigen::SelfAdjointEigenSolver<Mat> eig(p.shape, Eigen::EigenvaluesOnly);
    if (eig.info() != Eigen::Success) return Containment::kUnresolved;
    l_max = std::max(0.0, eig.eigenvalues().maxCoeff());
  }
  return std::sqrt(widen * l_max) > threshold ? Containment::kContained : Containment::kUnresolved;
}

double ScaledDistance(const ScaledProblem& p, const Eigen::LLT<Mat>& llt, bool cholesky) {
  if (cholesky) return llt.matrixL().solve(p.offset).squaredNorm();
  const EigenForm form = Decompose(p);
  return form.ok ? EigenDistance(form) : kNaN;
}

bool UseCholesky(const Eigen::LLT<Mat>& llt) {
  return llt.info() == Eigen::Success && llt.rcond() > kCholeskyRcond;
}

}  // namespace

// Defined here rather than in ellipsoid.cc: the distance shares its scaling with the verdict.
double Ellipsoid::NormalizedDistance(const VecRef& x) const {
  if (x.size() != dim()) {
    throw std::invalid_argument("Ellipsoid::NormalizedDistance: point has the wrong size");
  }
  if (dim() == 0) return 0;
  if (!x.allFinite() || !center().allFinite() || !shape().allFinite()) return kNaN;
  const ScaledProblem p = Scale(*this, x);
  if (p.coincident) return 0;
  const Eigen::LLT<Mat> llt(p.shape);
  return ScaledDistance(p, llt, UseCholesky(llt));
}

bool Ellipsoid::Contains(const VecRef& x) const {
  return CheckContainment(*this, x).verdict == Containment::kContained;
}

std::string_view ToString(Containment verdict) {
  switch (verdict) {
    case Containment::kContained:
      return "contained";
    case Containment::kMissed:
      return "missed";
    case Containment::kUnresolved:
      return "unresolved";
  }
  return "unknown";
}

double PositionResolution(const VecRef& center, const VecRef& x) {
  if (center.size() != x.size()) {
    throw std::invalid_argument("PositionResolution: the point and the centre differ in size");
  }
  const double terms = static_cast<double>(x.size()) + 2;
  const double gamma = terms * kUnitRoundoff / (1 - terms * kUnitRoundoff);
  // stableNorm: the magnitudes may be near the largest double, whose squares overflow.
  return 4 * gamma * center.cwiseAbs().cwiseMax(x.cwiseAbs()).stableNorm();
}

bool WithinDistanceOfAxisEllipsoid(const VecRef& z, const VecRef& w, double r) {
  if (z.size() != w.size()) {
    throw std::invalid_argument(
        "WithinDistanceOfAxisEllipsoid: the point and the semi-axes differ in size");
  }
  return WithinDistance(z, w, r);
}

ContainmentCheck CheckContainment(const Ellipsoid& set, const VecRef& x) {
  if (x.size() != set.dim()) {
    throw std::invalid_argument(
        fmt::format("CheckContainment: the point has {} entries, the set {}", x.size(), set.dim()));
  }
  ContainmentCheck out;
  if (set.dim() == 0) return out;
  if (!x.allFinite() || !set.center().allFinite() || !set.shape().allFinite()) {
    return {Containment::kUnresolved, kNaN};
  }
  const ScaledProblem p = Scale(set, x);
  if (p.coincident) return out;
  const double widen = 1 + kContainmentTol;

  // Fast path: a comfortably full-rank shape.
  Eigen::LLT<Mat> llt(p.shape);
  std::optional<EigenForm> form;
  double distance = kNaN;
  const bool cholesky = UseCholesky(llt);
  if (cholesky) {
    const Vec w = llt.matrixL().solve(p.offset);
    distance = w.squaredNorm();
    out.distance = distance;
    if (distance <= widen) return {Resolvability(p, nullptr), distance};
    // Sound bounds on the Euclidean distance D from x to E' = E(c, widen P) (scaled units).
    const double norm = p.offset.norm();
    if (std::isfinite(distance)) {
      // The radial point c + (x - c) / sqrt(distance / widen) lies on E': D <= |x - c| (1 -
      // 1 / sqrt(distance / widen)).
      const double upper = norm * (1 - std::sqrt(widen / distance));
      if (upper <= p.resolution) return {Resolvability(p, nullptr), distance};
      // The hyperplane with normal g = P^-1 (x - c) separates x from E': D >= (g^T (x - c) -
      // h_E'(g)) / |g| = sqrt(d) (sqrt(d) - sqrt(widen)) / |g|.
      const Vec g = llt.matrixL().transpose().solve(w);
      const double lower =
          std::sqrt(distance) * (std::sqrt(distance) - std::sqrt(widen)) / g.norm();
      if (lower > p.resolution) return {Containment::kMissed, distance};
    }
    // E' lies in the ball of radius sqrt(widen l_max) <= sqrt(widen tr P) around c.
    if (norm - std::sqrt(widen * p.shape.trace()) > p.resolution) {
      return {Containment::kMissed, distance};
    }
  }
  form = Decompose(p);
  if (!form->ok) return {Containment::kUnresolved, kNaN};
  if (!cholesky) {
    distance = EigenDistance(*form);
    out.distance = distance;
    if (distance <= widen) return {Resolvability(p, &*form), distance};
  }
  if (std::isnan(distance)) return {Containment::kUnresolved, distance};
  const Vec widened = widen * form->lambda;
  if (!WithinDistance(form->z, widened, p.resolution)) return {Containment::kMissed, distance};
  return {Resolvability(p, &*form), distance};
}

}  // namespace bb

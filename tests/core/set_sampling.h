// Test helpers for the set-geometry soundness tests: random shapes of every kind (full, badly
// conditioned, rank-deficient, segments, zero, axis-flat) with an explicit factor P = F F^T, points
// on and in E(c, F F^T) = {c + F z : |z| <= 1}, and a containment assertion that reports the
// normalised distance.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "bb/core/ellipsoid.h"
#include "bb/core/linalg.h"
#include "bb/core/random.h"
#include "support/random_matrices.h"

namespace bb::testing {

enum class ShapeKind { kFull, kIllConditioned, kRankDeficient, kSegment, kZero, kAxisFlat };
inline constexpr int kNumShapeKinds = 6;

inline const char* ShapeKindName(ShapeKind kind) {
  switch (kind) {
    case ShapeKind::kFull:
      return "full";
    case ShapeKind::kIllConditioned:
      return "ill-conditioned";
    case ShapeKind::kRankDeficient:
      return "rank-deficient";
    case ShapeKind::kSegment:
      return "segment";
    case ShapeKind::kZero:
      return "zero";
    case ShapeKind::kAxisFlat:
      return "axis-flat";
  }
  return "?";
}

// E(c, F F^T) with its factor F (n x k, k may be 0).
struct FactoredSet {
  Vec center;
  Mat factor;
  Ellipsoid set() const { return Ellipsoid::Unchecked(center, factor * factor.transpose()); }
  Mat shape() const { return factor * factor.transpose(); }
};

// A factor of the given kind; `scale` multiplies the semi-axes.
inline Mat RandomFactor(Rng& rng, int n, ShapeKind kind, double scale) {
  switch (kind) {
    case ShapeKind::kFull:
      return scale * RandomGaussian(rng, n, n) / std::sqrt(double(n));
    case ShapeKind::kIllConditioned: {
      // Semi-axes over 2.5 decades: cond(P) up to 1e5. A distance computed in double precision
      // is accurate to ~n eps cond(P) relative, so this is about as ill-conditioned as a check at
      // kContainmentTol = 1e-9 can go (degenerate shapes are the other kinds).
      Vec axes(n);
      for (int i = 0; i < n; ++i) axes(i) = std::pow(10.0, -Uniform(rng, 0.0, 2.5));
      return scale * RandomOrthogonal(rng, n) * axes.asDiagonal();
    }
    case ShapeKind::kRankDeficient: {
      const int rank = n == 1 ? 1 : 1 + static_cast<int>(Uniform(rng, 0, n - 1));
      return scale * RandomGaussian(rng, n, rank) / std::sqrt(double(rank));
    }
    case ShapeKind::kSegment:
      return scale * RandomGaussian(rng, n, 1);
    case ShapeKind::kZero:
      return Mat::Zero(n, 0);
    case ShapeKind::kAxisFlat: {
      Mat f = Mat::Zero(n, n);
      for (int i = 0; i < n; ++i)
        f(i, i) = Uniform(rng, 0, 1) < 0.4 ? 0.0 : scale * Uniform(rng, 0.1, 1);
      return f;
    }
  }
  return Mat::Zero(n, 0);
}

inline ShapeKind RandomKind(Rng& rng) {
  return static_cast<ShapeKind>(static_cast<int>(Uniform(rng, 0, kNumShapeKinds)));
}

// Scales from 1e-6 to 1e6 (log-uniform).
inline double RandomScale(Rng& rng) { return std::pow(10.0, Uniform(rng, -6.0, 6.0)); }

inline FactoredSet RandomSet(Rng& rng, int n, ShapeKind kind, double scale) {
  FactoredSet s;
  s.center = scale * RandomGaussian(rng, n, 1);
  s.factor = RandomFactor(rng, n, kind, scale);
  return s;
}

// c + F z with |z| = 1 (a boundary point; the centre for a zero factor).
inline Vec BoundaryPoint(Rng& rng, const FactoredSet& s) {
  if (s.factor.cols() == 0) return s.center;
  return s.center + s.factor * UniformOnSphere(rng, static_cast<int>(s.factor.cols()));
}

// c + F z with |z| <= 1 uniform.
inline Vec InteriorPoint(Rng& rng, const FactoredSet& s) {
  if (s.factor.cols() == 0) return s.center;
  return s.center + s.factor * UniformInBall(rng, static_cast<int>(s.factor.cols()));
}

// Pass when the normalised distance is <= 1 + tol or the containment verdict is kContained; the
// message names the distance.
inline ::testing::AssertionResult InSet(const Ellipsoid& set, const Vec& x,
                                        double tol = kContainmentTol) {
  // The containment verdict (containment.h): computed points of thin and flat sets need its
  // position resolution. A looser tol also accepts the plain distance.
  const double distance = set.NormalizedDistance(x);
  if (distance <= 1 + tol || set.Contains(x)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure()
         << "normalised distance " << distance << " > 1 + " << tol << " and not contained";
}

// The largest t in [0, t_max] with inside(z0 + t u), by bisection, for a convex set given by an
// exact membership test with inside(z0) true: a point on the boundary of the set (inside it).
inline Vec RayCast(const std::function<bool(const Vec&)>& inside, const Vec& z0, const Vec& u,
                   double t_max) {
  double lo = 0, hi = t_max;
  if (inside(z0 + hi * u)) return z0 + hi * u;
  for (int i = 0; i < 80; ++i) {
    const double mid = 0.5 * (lo + hi);
    (inside(z0 + mid * u) ? lo : hi) = mid;
  }
  return z0 + lo * u;
}

// Points of a convex set given by `inside` in the unit-ball coordinates z of a k-dimensional
// ellipsoid (k = z_inside.size()), mapped to x by to_x and appended to `points`: the unit-sphere
// samples that lie in the set (20 count tries), then, when z_inside is in the set, `count` points
// of its boundary by RayCast from z_inside in random directions.
inline void AppendSphereAndBoundaryPoints(const std::function<bool(const Vec&)>& inside,
                                          const std::function<Vec(const Vec&)>& to_x,
                                          const Vec& z_inside, int count, Rng& rng,
                                          std::vector<Vec>& points) {
  const int k = static_cast<int>(z_inside.size());
  for (int i = 0; i < 20 * count; ++i) {
    const Vec z = UniformOnSphere(rng, k);
    if (inside(z)) points.push_back(to_x(z));
  }
  if (!inside(z_inside)) return;
  for (int i = 0; i < count; ++i) {
    points.push_back(to_x(RayCast(inside, z_inside, UniformOnSphere(rng, k), 2.0)));
  }
}

}  // namespace bb::testing

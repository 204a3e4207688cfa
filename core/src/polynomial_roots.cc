#include "polynomial_roots.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace bb::intersection_internal {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Newton iterations for the convex cubic; it converges monotonically, quadratically near the
// root, and from the Fujiwara bound in well under 100 steps.
constexpr int kMaxNewton = 100;

}  // namespace

double LastSignChange(double c3, double c2, double c1, double c0) {
  auto value = [&](double t) { return ((c3 * t + c2) * t + c1) * t + c0; };
  auto slope = [&](double t) { return (3 * c3 * t + 2 * c2) * t + c1; };
  if (!(c3 > 0) && !(c2 > 0)) {
    if (c1 > 0) return c0 < 0 ? -c0 / c1 : 0.0;
    return (c1 < 0 || c0 < 0) ? kInf : 0.0;
  }
  double t_min = 0;  // right of t_min the cubic increases
  if (c0 >= 0) {
    if (c1 >= 0) return 0;  // every coefficient >= 0: positive on t > 0
    // The minimum of the cubic on t > 0 (positive root of its derivative, stable form).
    t_min = -c1 / (c2 + std::sqrt(c2 * c2 - 3 * c3 * c1));
    if (value(t_min) >= 0) return 0;
  }
  // A start right of the last root: Fujiwara's bound on every root, improved by the roots of the
  // linear and quadratic parts (the cubic is >= them for t >= 0, so it is positive there too).
  double t = 1;
  if (c3 > 0) {
    t = 2 * std::max({c2 / c3, std::sqrt(std::abs(c1) / c3), std::cbrt(std::abs(c0) / (2 * c3))});
  } else {
    t = 2 * std::max(std::abs(c1) / c2, std::sqrt(std::abs(c0) / c2));
  }
  if (c0 < 0 && c1 > 0) t = std::min(t, -c0 / c1);
  const double disc = c1 * c1 - 4 * c2 * c0;
  if (c2 > 0 && disc >= 0) {
    const double root = std::sqrt(disc);
    const double largest = c1 < 0 ? (-c1 + root) / (2 * c2) : (2 * -c0) / (c1 + root);
    if (largest > 0) t = std::min(t, largest);
  }
  t = std::max({t, t_min, std::numeric_limits<double>::min()});
  for (int i = 0; i < 2000 && !(value(t) > 0); ++i) t *= 2;  // only if rounded low
  // Newton from the right of the last root of a convex increasing function is monotone.
  for (int i = 0; i < kMaxNewton; ++i) {
    const double v = value(t);
    if (!(v > 0)) break;
    const double step = v / slope(t);
    if (!(step > 0)) break;
    const double next = t - step;
    if (!(next > 0)) break;
    t = next;
    // The objective is flat at its stationary point: 1e-13 relative in t is plenty.
    if (step <= 1e-13 * t) break;
  }
  return t;
}

double LastSignChangeQuadratic(double a2, double a1, double a0) {
  if (!(a2 > 0)) return LastSignChange(0, 0, a1, a0);
  const double disc = a1 * a1 - 4 * a2 * a0;
  if (!(disc > 0)) return 0;
  const double root = std::sqrt(disc);
  // The larger root, without cancellation.
  const double t = a1 < 0 ? (-a1 + root) / (2 * a2) : (2 * a0) / (-a1 - root);
  return t > 0 ? t : 0.0;
}

}  // namespace bb::intersection_internal

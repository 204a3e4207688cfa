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

// Newton stops after a step below this share of t. The error left is then about C step^2 with
// C = t f'' / (2 f') at the root, O(1) at a simple root (<= 1e-12 C relative), and about one step
// next to a double root, where convergence is linear. Either is plenty: the objective whose
// stationary point t is has zero slope there, so a relative error e in t changes it by O(e^2).
// From DepressedCubicLargestRoot's guess (~2e-7) one step usually suffices.
constexpr double kNewtonStep = 1e-6;

// cos(acos(2 s^2 - 1) / 3) = cos(2 acos(s) / 3) on s in [0, 1] (a smooth function of s, unlike
// of 2 s^2 - 1): the least-squares Chebyshev fit of degree 7, in the power basis, with a maximum
// relative error of 1.4e-7.
constexpr double kCosThirdFit[] = {0.5000000703,   0.5773451546,  -0.1110192877,   0.05275024425,
                                   -0.03001440539, 0.01576071483, -0.005900102082, 0.001077623337};

// Newton from the right of the last root of a convex increasing function: monotone.
template <typename Value, typename Slope>
double NewtonFromTheRight(const Value& value, const Slope& slope, double t) {
  for (int i = 0; i < kMaxNewton; ++i) {
    const double v = value(t);
    if (!(v > 0)) break;
    const double step = v / slope(t);
    if (!(step > 0)) break;
    const double next = t - step;
    if (!(next > 0)) break;
    t = next;
    if (step <= kNewtonStep * t) break;
  }
  return t;
}

}  // namespace

double DepressedCubicLargestRoot(double p, double q) {
  if (!(p < 0)) return 0;
  // With w = sqrt(-p / 3) the three real roots are 2 w cos((acos(x) - 2 pi k) / 3), x = -q / (2
  // w^3); the largest is k = 0. |x| > 1 means one real root.
  const double w_sq = -p / 3;
  const double w = std::sqrt(w_sq);
  const double x = -q / (2 * w_sq * w);
  if (!(std::abs(x) <= 1)) return 0;
  const double s = std::sqrt(0.5 * (1 + x));
  // Estrin's scheme: the same polynomial in three dependent steps instead of Horner's seven (this
  // estimate is on the strip update's critical path).
  const double* c = kCosThirdFit;
  const double s2 = s * s;
  const double s4 = s2 * s2;
  const double low = (c[0] + c[1] * s) + (c[2] + c[3] * s) * s2;
  const double high = (c[4] + c[5] * s) + (c[6] + c[7] * s) * s2;
  const double cos_third = low + high * s4;
  return 2 * w * cos_third;
}

double LastSignChange(double c3, double c2, double c1, double c0, bool shifted_depressed) {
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
  // A start right of the last root. From a guess where the cubic increases: itself when the cubic
  // is positive there (convex and increasing: past the last root), else one Newton step, which
  // lands at or past the last root (a convex function lies above its tangent). With c2 = 3 c3,
  // c3 (t + 1)^3 + (c1 - 3 c3)(t + 1) + (c0 - c1 + 2 c3) is the cubic: u = t + 1 has p and q below.
  const double start = shifted_depressed && c3 > 0
                           ? DepressedCubicLargestRoot((c1 - c2) / c3, (c0 - c1 + 2 * c3) / c3) - 1
                           : 0.0;
  if (start > 0 && std::isfinite(start)) {
    const double g = slope(start);
    if (g > 0) {
      // One Newton step from the guess lands at or right of the last root (a convex function
      // lies above its tangent); when that step is already below the stopping tolerance it is
      // the root, as NewtonFromTheRight's own first step would find.
      const double step = value(start) / g;
      const double t = start - step;
      if (std::abs(step) <= kNewtonStep * t && t > 0) return t;
      if (std::isfinite(t)) return NewtonFromTheRight(value, slope, t);
    }
  }
  // Else Fujiwara's bound on every root, improved by the roots of the linear and quadratic parts
  // (the cubic is >= them for t >= 0, so it is positive there too).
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
  return NewtonFromTheRight(value, slope, t);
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

#include "bb/core/interval_box.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace bb {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Unit roundoff u = 2^-53 and the smallest subnormal (the absolute error of an underflowing
// product is at most half of it).
constexpr double kUnitRoundoff = std::numeric_limits<double>::epsilon() / 2;
constexpr double kTiny = std::numeric_limits<double>::denorm_min();
// 2^-44 = 512 u: the radius of a narrowed axis is at least this fraction of its centre.
constexpr double kMinRelativeWidth = 0x1p-44;

double Down(double x) { return std::nextafter(x, -kInf); }
double Up(double x) { return std::nextafter(x, kInf); }

// Relative slack for a quantity computed with `terms` rounded operations: gamma_k =
// k u / (1 - k u) bounds the relative error of a k-term sum of products (Higham, Accuracy and
// Stability of Numerical Algorithms, 2nd ed., sec. 3.1); 4 (k + 3) u is more than twice that
// for every k below 2^49, which leaves room for the few roundings of the formula that applies it.
double Slack(int terms) { return 4.0 * (terms + 3) * kUnitRoundoff; }

// [lo, hi] / s for s != 0, rounded outward.
void DivideOutward(double lo, double hi, double s, double& out_lo, double& out_hi) {
  if (s > 0) {
    out_lo = Down(lo / s);
    out_hi = Up(hi / s);
  } else {
    out_lo = Down(hi / s);
    out_hi = Up(lo / s);
  }
}

// Narrows axis j of the box to [lo, hi]; false when the intersection is empty. The axis is only
// rewritten when the strip cuts it, so that an uninformative row costs no outward rounding.
bool NarrowAxis(Eigen::Ref<Vec> c, Eigen::Ref<Vec> h, Eigen::Index j, double lo, double hi) {
  const double box_lo = Down(c(j) - h(j));
  const double box_hi = Up(c(j) + h(j));
  if (lo <= box_lo && hi >= box_hi) return true;
  const double new_lo = std::max(lo, box_lo);
  const double new_hi = std::min(hi, box_hi);
  if (!(new_lo <= new_hi)) return false;
  // Halving is exact away from the subnormals, and the radius is rounded up from both ends, so
  // [c - h, c + h] contains [new_lo, new_hi] in exact arithmetic.
  const double mid = 0.5 * new_lo + 0.5 * new_hi;
  c(j) = mid;
  // The exact intersection may be a single point (a strip tangent to the box under vertex
  // noise); a box that thin cannot be told from a miss by any check that allows for the rounding
  // of where the box and the truth are (containment.h: resolvable sets). A floor of
  // kMinRelativeWidth |mid| on the radius only enlarges the box, so it stays sound.
  h(j) = std::max({Up(new_hi - mid), Up(mid - new_lo), kMinRelativeWidth * std::abs(mid)});
  return true;
}

}  // namespace

void IntervalPredict(const SparseMat& a, const SparseMat& b, const VecRef& c, const VecRef& h,
                     const VecRef& u, const VecRef& q, Eigen::Ref<Vec> c_out,
                     Eigen::Ref<Vec> h_out) {
  for (Eigen::Index i = 0; i < a.outerSize(); ++i) {
    double centre = 0;
    double magnitude = 0;  // sum |a_ij c_j| + sum |b_ij u_j|: scales the centre's rounding error
    double radius = 0;     // sum |a_ij| h_j
    int terms = 1;         // + q_i
    for (SparseMat::InnerIterator it(a, i); it; ++it) {
      const double product = it.value() * c(it.col());
      centre += product;
      magnitude += std::abs(product);
      radius += std::abs(it.value()) * h(it.col());
      ++terms;
    }
    for (SparseMat::InnerIterator it(b, i); it; ++it) {
      const double product = it.value() * u(it.col());
      centre += product;
      magnitude += std::abs(product);
      ++terms;
    }
    radius += q(i);
    // Exact radius needed: |A|h + q (rounded down by at most gamma_k of itself) plus the centre's
    // error, at most gamma_k (|A||c| + |B||u|), plus k half-subnormals for underflowed products.
    const double slack = Slack(terms);
    c_out(i) = centre;
    h_out(i) = (radius + slack * magnitude) * (1 + slack) + (terms + 3) * kTiny;
  }
}

bool IntervalIntersectStrips(const SparseMat& c_rows, const VecRef& y, const VecRef& r,
                             Eigen::Ref<Vec> c, Eigen::Ref<Vec> h) {
  for (Eigen::Index i = 0; i < c_rows.outerSize(); ++i) {
    const double y_lo = Down(y(i) - r(i));
    const double y_hi = Up(y(i) + r(i));
    int terms = 0;
    Eigen::Index only_col = -1;
    double only_value = 0;
    double sum_centre = 0;     // sum s_k c_k
    double sum_magnitude = 0;  // sum |s_k c_k|
    double sum_radius = 0;     // sum |s_k| h_k
    for (SparseMat::InnerIterator it(c_rows, i); it; ++it) {
      if (it.value() == 0) continue;
      const double product = it.value() * c(it.col());
      sum_centre += product;
      sum_magnitude += std::abs(product);
      sum_radius += std::abs(it.value()) * h(it.col());
      only_col = it.col();
      only_value = it.value();
      ++terms;
    }
    if (terms == 0) {
      // 0 = y_i + v_i: consistent only when 0 is in the strip.
      if (y_lo > 0 || y_hi < 0) return false;
      continue;
    }
    if (terms == 1) {
      double lo = 0;
      double hi = 0;
      DivideOutward(y_lo, y_hi, only_value, lo, hi);
      if (!NarrowAxis(c, h, only_col, lo, hi)) return false;
      continue;
    }
    // The others' range, from the box before this row (narrowing inside the row would be
    // tighter, but every bound below stays valid for the box as it was, which contains the new
    // one): rest = (sum_centre - s_j c_j) +- (sum_radius - |s_j| h_j), each difference wrong by
    // at most Slack(terms) (sum_magnitude + sum_radius) after the rounding of the sums and of the
    // subtraction.
    const double slack = Up(Slack(terms) * Up(sum_magnitude + sum_radius)) + (terms + 3) * kTiny;
    for (SparseMat::InnerIterator it(c_rows, i); it; ++it) {
      const double s = it.value();
      if (s == 0) continue;
      const Eigen::Index j = it.col();
      const double rest_centre = sum_centre - s * c(j);
      const double rest_radius = sum_radius - std::abs(s) * h(j);
      const double rest_hi = Up(Up(rest_centre + std::max(rest_radius, 0.0)) + slack);
      const double rest_lo = Down(Down(rest_centre - std::max(rest_radius, 0.0)) - slack);
      double lo = 0;
      double hi = 0;
      DivideOutward(Down(y_lo - rest_hi), Up(y_hi - rest_lo), s, lo, hi);
      if (!NarrowAxis(c, h, j, lo, hi)) return false;
    }
  }
  return true;
}

void BoundingHalfWidthsUp(const MatRef& shape, Eigen::Ref<Vec> h) {
  for (Eigen::Index i = 0; i < h.size(); ++i) h(i) = Up(std::sqrt(std::max(shape(i, i), 0.0)));
}

double BoxNormalisedDistance(const VecRef& c, const VecRef& h, const VecRef& x) {
  double worst = 0;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double offset = std::abs(x(i) - c(i));
    if (std::isnan(offset) || std::isnan(h(i))) return std::numeric_limits<double>::quiet_NaN();
    if (offset == 0) continue;
    worst = std::max(worst, h(i) > 0 ? offset / h(i) : kInf);
  }
  return worst;
}

IntervalBoxFilter::IntervalBoxFilter(const SparseMat& a, const SparseMat& b,
                                     const SparseMat& c_rows, Vec q, Vec r)
    : a_(a),
      b_(b),
      c_rows_(c_rows),
      q_(std::move(q)),
      r_(std::move(r)),
      centre_(Vec::Zero(a_.rows())),
      half_(Vec::Zero(a_.rows())),
      next_centre_(a_.rows()),
      next_half_(a_.rows()) {
  a_.makeCompressed();
  b_.makeCompressed();
  c_rows_.makeCompressed();
}

void IntervalBoxFilter::Reset(const VecRef& centre, const VecRef& half) {
  centre_ = centre;
  half_ = half;
}

void IntervalBoxFilter::Predict(const VecRef& u) {
  IntervalPredict(a_, b_, centre_, half_, u, q_, next_centre_, next_half_);
  centre_.swap(next_centre_);
  half_.swap(next_half_);
}

bool IntervalBoxFilter::Update(const VecRef& y) {
  next_centre_ = centre_;
  next_half_ = half_;
  if (!IntervalIntersectStrips(c_rows_, y, r_, next_centre_, next_half_)) return false;
  centre_.swap(next_centre_);
  half_.swap(next_half_);
  return true;
}

}  // namespace bb

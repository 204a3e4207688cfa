#include "sampling.h"

#include <array>
#include <cmath>

#include "bb/core/psd_factor.h"

namespace bb::envs_internal {
namespace {

struct CachedAxes {
  Mat shape;
  std::shared_ptr<const Mat> axes;
};

// Process and observation bounds alternate within a trial, and a thread may interleave a few
// cells; four entries cover that without a lookup structure.
constexpr int kCacheSize = 4;

}  // namespace

std::shared_ptr<const Mat> PrincipalAxes(const MatRef& shape) {
  thread_local std::array<CachedAxes, kCacheSize> cache;
  thread_local int next = 0;
  for (const CachedAxes& entry : cache) {
    if (entry.axes && entry.shape.rows() == shape.rows() && entry.shape.cols() == shape.cols() &&
        entry.shape == shape) {
      return entry.axes;
    }
  }
  CachedAxes& slot = cache[static_cast<std::size_t>(next)];
  next = (next + 1) % kCacheSize;
  slot.shape = shape;
  slot.axes = std::make_shared<const Mat>(PsdRangeFactor(shape));
  return slot.axes;
}

int WhitenedDim(const NoiseBound& bound) {
  if (bound.is_box()) return bound.dim();
  return static_cast<int>(PrincipalAxes(bound.ellipsoid_shape())->cols());
}

Vec FromWhitened(const NoiseBound& bound, const VecRef& z) {
  if (bound.is_box()) return bound.half_widths().cwiseProduct(z);
  return *PrincipalAxes(bound.ellipsoid_shape()) * z;
}

Vec AnchorPoint(const NoiseBound& bound) {
  if (bound.is_box()) return bound.half_widths();
  const Mat& q = bound.ellipsoid_shape();
  const Vec q_ones = q.rowwise().sum();
  const double norm2 = q_ones.sum();  // 1^T Q 1
  const double scale = q.size() == 0 ? 0.0 : q.cwiseAbs().maxCoeff();
  if (norm2 > kRankTol * scale * static_cast<double>(q.rows())) return q_ones / std::sqrt(norm2);
  const auto axes = PrincipalAxes(q);
  if (axes->cols() == 0) return Vec::Zero(bound.dim());
  return axes->col(0);
}

Vec SampleInEllipsoid(const Ellipsoid& set, Rng& rng) {
  const auto axes = PrincipalAxes(set.shape());
  if (axes->cols() == 0) return set.center();
  return set.center() + *axes * UniformInBall(rng, static_cast<int>(axes->cols()));
}

Vec SampleOnEllipsoidBoundary(const Ellipsoid& set, Rng& rng) {
  const auto axes = PrincipalAxes(set.shape());
  if (axes->cols() == 0) return set.center();
  return set.center() + *axes * UniformOnSphere(rng, static_cast<int>(axes->cols()));
}

}  // namespace bb::envs_internal

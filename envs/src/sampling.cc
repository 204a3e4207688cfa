#include "sampling.h"

#include <array>
#include <cmath>
#include <vector>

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

void FromWhitenedInto(const NoiseBound& bound, const VecRef& z, Eigen::Ref<Vec> out) {
  if (bound.is_box()) {
    out = bound.half_widths().cwiseProduct(z);
  } else {
    out.noalias() = *PrincipalAxes(bound.ellipsoid_shape()) * z;
  }
}

// One vector per r, so that the process and observation bounds, of different ranks, do not
// resize one vector back and forth.
Vec& WhitenedScratch(int r) {
  thread_local std::vector<Vec> by_size;
  const auto index = static_cast<std::size_t>(r);
  if (by_size.size() <= index) by_size.resize(index + 1);
  Vec& v = by_size[index];
  if (v.size() != r) v.resize(r);
  return v;
}

namespace {

// UniformOnSphere's draws (core/random.cc) into v.
void SphereInto(Rng& rng, Vec& v) {
  double norm = 0;
  do {
    for (Eigen::Index i = 0; i < v.size(); ++i) v(i) = StandardNormal(rng);
    norm = v.norm();
  } while (norm < 1e-300);
  v /= norm;
}

}  // namespace

Vec& ScratchUniformOnSphere(Rng& rng, int r) {
  Vec& v = WhitenedScratch(r);
  SphereInto(rng, v);
  return v;
}

Vec& ScratchUniformInBall(Rng& rng, int r) {
  // UniformInBall: the radius first, then the direction.
  const double radius = std::pow(Uniform(rng, 0.0, 1.0), 1.0 / r);
  Vec& v = WhitenedScratch(r);
  SphereInto(rng, v);
  v *= radius;
  return v;
}

// AnchorPoint into `out` (resized to the bound's dimension; a stored vector, as AnchorPoint's
// arithmetic assumes).
void AnchorPointInto(const NoiseBound& bound, Vec& out) {
  if (bound.is_box()) {
    out = bound.half_widths();
    return;
  }
  const Mat& q = bound.ellipsoid_shape();
  out = q.rowwise().sum();         // Q 1
  const double norm2 = out.sum();  // 1^T Q 1
  const double scale = q.size() == 0 ? 0.0 : q.cwiseAbs().maxCoeff();
  if (norm2 > kRankTol * scale * static_cast<double>(q.rows())) {
    out /= std::sqrt(norm2);
    return;
  }
  const auto axes = PrincipalAxes(q);
  if (axes->cols() == 0) {
    out.setZero(bound.dim());
    return;
  }
  out = axes->col(0);
}

Vec AnchorPoint(const NoiseBound& bound) {
  Vec out;
  AnchorPointInto(bound, out);
  return out;
}

const Vec& ScratchAnchorPoint(const NoiseBound& bound) {
  thread_local std::vector<Vec> by_dim;
  const auto index = static_cast<std::size_t>(bound.dim());
  if (by_dim.size() <= index) by_dim.resize(index + 1);
  Vec& v = by_dim[index];
  if (v.size() != bound.dim()) v.resize(bound.dim());
  AnchorPointInto(bound, v);
  return v;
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

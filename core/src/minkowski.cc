#include "bb/core/minkowski.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace bb {
namespace {

// The min-determinant fixed point stops when no weight changes by more than this (relative). The
// objective is flat at the optimum (quadratic in the weights), so 1e-10 in alpha is ~1e-20 in
// log det: far below anything a caller can see.
constexpr double kWeightTol = 1e-10;

}  // namespace

std::string_view ToString(SetCriterion criterion) {
  switch (criterion) {
    case SetCriterion::kMinTrace:
      return "trace";
    case SetCriterion::kMinDeterminant:
      return "determinant";
  }
  return "unknown";
}

std::optional<SetCriterion> SetCriterionFromString(std::string_view text) {
  if (text == "trace") return SetCriterion::kMinTrace;
  if (text == "determinant") return SetCriterion::kMinDeterminant;
  return std::nullopt;
}

MinkowskiSumBuilder::MinkowskiSumBuilder(int n, int max_shapes, int max_segments,
                                         int max_iterations)
    : n_(n),
      max_shapes_(max_shapes),
      max_segments_(max_segments),
      max_iterations_(max_iterations),
      // Sized here, not assigned later: copying an LLT that never computed reads its
      // uninitialised status (UBSan reports it).
      llt_(n < 0 ? 0 : n) {
  if (n < 0 || max_shapes < 0 || max_segments < 0 || max_iterations < 1) {
    throw std::invalid_argument(
        fmt::format("MinkowskiSumBuilder: bad sizes n = {}, shapes = {}, segments = {}, "
                    "iterations = {}",
                    n, max_shapes, max_segments, max_iterations));
  }
  shapes_.resize(n, static_cast<Eigen::Index>(n) * max_shapes);
  segments_.resize(n, max_segments);
  axes_.assign(max_segments, 0);
  axis_widths_.resize(max_segments);
  const int max_terms = max_shapes + max_segments;
  alpha_ = Vec::Zero(max_terms);
  trial_alpha_.resize(max_terms);
  sqrt_trace_.resize(max_terms);
  sum_.resize(n, n);
  inverse_.resize(n, n);
}

void MinkowskiSumBuilder::set_max_iterations(int iterations) {
  if (iterations < 1) throw std::invalid_argument("MinkowskiSumBuilder: iterations must be >= 1");
  max_iterations_ = iterations;
}

void MinkowskiSumBuilder::Clear() {
  num_shapes_ = 0;
  num_segments_ = 0;
  num_axes_ = 0;
}

void MinkowskiSumBuilder::AddShape(const MatRef& shape) {
  if (shape.rows() != n_ || shape.cols() != n_) {
    throw std::invalid_argument(fmt::format("MinkowskiSumBuilder::AddShape: {} x {} shape in R^{}",
                                            shape.rows(), shape.cols(), n_));
  }
  if (num_shapes_ >= max_shapes_) {
    throw std::invalid_argument("MinkowskiSumBuilder::AddShape: capacity exhausted");
  }
  shapes_.middleCols(static_cast<Eigen::Index>(num_shapes_) * n_, n_) = shape;
  ++num_shapes_;
}

void MinkowskiSumBuilder::AddSegment(const VecRef& g) {
  if (g.size() != n_) {
    throw std::invalid_argument("MinkowskiSumBuilder::AddSegment: wrong dimension");
  }
  if (num_segments_ + num_axes_ >= max_segments_) {
    throw std::invalid_argument("MinkowskiSumBuilder::AddSegment: capacity exhausted");
  }
  segments_.col(num_segments_) = g;
  ++num_segments_;
}

void MinkowskiSumBuilder::AddAxisSegment(int axis, double half_width) {
  if (axis < 0 || axis >= n_) {
    throw std::invalid_argument("MinkowskiSumBuilder::AddAxisSegment: axis out of range");
  }
  if (num_segments_ + num_axes_ >= max_segments_) {
    throw std::invalid_argument("MinkowskiSumBuilder::AddAxisSegment: capacity exhausted");
  }
  axes_[num_axes_] = axis;
  axis_widths_(num_axes_) = std::abs(half_width);
  ++num_axes_;
}

double MinkowskiSumBuilder::TermTrace(int term) const {
  if (term < num_shapes_) {
    return std::max(0.0, shapes_.middleCols(static_cast<Eigen::Index>(term) * n_, n_).trace());
  }
  term -= num_shapes_;
  if (term < num_segments_) return segments_.col(term).squaredNorm();
  term -= num_segments_;
  return axis_widths_(term) * axis_widths_(term);
}

void MinkowskiSumBuilder::AddScaledTerm(int term, double inv_alpha, Eigen::Ref<Mat> out) const {
  if (term < num_shapes_) {
    out += inv_alpha * shapes_.middleCols(static_cast<Eigen::Index>(term) * n_, n_);
    return;
  }
  term -= num_shapes_;
  if (term < num_segments_) {
    const auto g = segments_.col(term);
    // Both triangles from the same products keep the sum exactly symmetric.
    for (int j = 0; j < n_; ++j) {
      const double gj = inv_alpha * g(j);
      for (int i = 0; i < n_; ++i) out(i, j) += g(i) * gj;
    }
    return;
  }
  term -= num_segments_;
  const int axis = axes_[term];
  out(axis, axis) += inv_alpha * axis_widths_(term) * axis_widths_(term);
}

double MinkowskiSumBuilder::TraceProduct(int term, const Mat& m) const {
  if (term < num_shapes_) {
    return m.cwiseProduct(shapes_.middleCols(static_cast<Eigen::Index>(term) * n_, n_)).sum();
  }
  term -= num_shapes_;
  if (term < num_segments_) {
    const auto g = segments_.col(term);
    double sum = 0;
    for (int j = 0; j < n_; ++j) sum += g(j) * m.col(j).dot(g);
    return sum;
  }
  term -= num_segments_;
  const int axis = axes_[term];
  return m(axis, axis) * axis_widths_(term) * axis_widths_(term);
}

void MinkowskiSumBuilder::FinishMinTrace(Eigen::Ref<Mat> out) {
  const int terms = num_terms();
  double total = 0;
  for (int i = 0; i < terms; ++i) {
    sqrt_trace_(i) = std::sqrt(TermTrace(i));
    total += sqrt_trace_(i);
  }
  out.setZero();
  alpha_.head(terms).setZero();
  if (!(total > 0)) return;
  // P = sum_i P_i / alpha_i with alpha_i = sqrt(tr P_i) / total.
  for (int i = 0; i < terms; ++i) {
    if (!(sqrt_trace_(i) > 0)) continue;
    alpha_(i) = sqrt_trace_(i) / total;
    AddScaledTerm(i, total / sqrt_trace_(i), out);
  }
}

bool MinkowskiSumBuilder::FinishMinDeterminant(Eigen::Ref<Mat> out) {
  const int terms = num_terms();
  FinishMinTrace(out);  // the starting point, and the fallback
  int nonzero = 0;
  for (int i = 0; i < terms; ++i) nonzero += alpha_(i) > 0 ? 1 : 0;
  if (n_ == 0 || nonzero <= 1) return nonzero == 1;  // one term: every criterion agrees

  // log det of sum_ through llt_ (left holding the factor); false when numerically singular.
  auto log_det = [&](double& value) {
    llt_.compute(sum_);
    if (llt_.info() != Eigen::Success) return false;
    const auto diag = llt_.matrixLLT().diagonal();
    // A pivot ratio below sqrt(kRankTol) means an eigenvalue ratio below ~kRankTol: numerically
    // singular, so log det and P^-1 would be dominated by round-off.
    if (!(diag.minCoeff() > std::sqrt(kRankTol) * diag.maxCoeff())) return false;
    value = 2 * diag.array().log().sum();
    return true;
  };

  sum_ = out;
  double best = 0;
  if (!log_det(best)) return false;  // singular for every alpha: keep min-trace
  trial_alpha_.head(terms) = alpha_.head(terms);
  for (int iter = 0; iter < max_iterations_; ++iter) {
    // llt_ holds the factor of P(trial_alpha_). Stationarity on the simplex:
    // alpha_i ∝ sqrt(tr(P^-1 P_i)).
    inverse_.setIdentity();
    llt_.solveInPlace(inverse_);
    double norm = 0;
    for (int i = 0; i < terms; ++i) {
      sqrt_trace_(i) = 0;
      if (!(trial_alpha_(i) > 0)) continue;
      sqrt_trace_(i) = std::sqrt(std::max(0.0, TraceProduct(i, inverse_)));
      norm += sqrt_trace_(i);
    }
    if (!(norm > 0) || !std::isfinite(norm)) break;
    double change = 0;
    for (int i = 0; i < terms; ++i) {
      if (!(trial_alpha_(i) > 0)) continue;
      // A weight that would reach 0 keeps a tiny share: alpha_i = 0 is outside the family.
      const double next = std::max(sqrt_trace_(i) / norm, 1e-300);
      change = std::max(change, std::abs(next / trial_alpha_(i) - 1));
      trial_alpha_(i) = next;
    }
    sum_.setZero();
    for (int i = 0; i < terms; ++i) {
      if (trial_alpha_(i) > 0) AddScaledTerm(i, 1 / trial_alpha_(i), sum_);
    }
    double value = 0;
    if (!log_det(value)) break;
    if (value < best) {
      best = value;
      out = sum_;
      alpha_.head(terms) = trial_alpha_.head(terms);
    }
    if (change < kWeightTol) break;
  }
  return true;
}

SetCriterion MinkowskiSumBuilder::Finish(SetCriterion criterion, Eigen::Ref<Mat> out) {
  if (out.rows() != n_ || out.cols() != n_) {
    throw std::invalid_argument("MinkowskiSumBuilder::Finish: output has the wrong size");
  }
  SetCriterion used = SetCriterion::kMinTrace;
  if (criterion == SetCriterion::kMinDeterminant && FinishMinDeterminant(out)) {
    used = SetCriterion::kMinDeterminant;
  } else if (criterion == SetCriterion::kMinTrace) {
    FinishMinTrace(out);
  }
  Symmetrize(out);
  return used;
}

Ellipsoid MinkowskiSum(std::span<const Ellipsoid> terms, SetCriterion criterion) {
  if (terms.empty()) throw std::invalid_argument("MinkowskiSum: no terms");
  const int n = terms.front().dim();
  MinkowskiSumBuilder builder(n, static_cast<int>(terms.size()), 0);
  Vec center = Vec::Zero(n);
  for (const Ellipsoid& term : terms) {
    if (term.dim() != n) throw std::invalid_argument("MinkowskiSum: terms differ in dimension");
    builder.AddShape(term.shape());
    center += term.center();
  }
  Mat shape(n, n);
  builder.Finish(criterion, shape);
  return Ellipsoid::Unchecked(std::move(center), std::move(shape));
}

Mat MinkowskiFamilyShape(const MatRef& p1, const MatRef& p2, double p) {
  if (!(p > 0) || !std::isfinite(p)) {
    throw std::invalid_argument(fmt::format("MinkowskiFamilyShape: p = {} is not > 0", p));
  }
  if (p1.rows() != p2.rows() || p1.cols() != p2.cols()) {
    throw std::invalid_argument("MinkowskiFamilyShape: shapes differ in size");
  }
  Mat shape = (1 + 1 / p) * p1 + (1 + p) * p2;
  Symmetrize(shape);
  return shape;
}

Ellipsoid MinkowskiSumFamily(const Ellipsoid& e1, const Ellipsoid& e2, double p) {
  if (e1.dim() != e2.dim()) throw std::invalid_argument("MinkowskiSumFamily: dimensions differ");
  return Ellipsoid::Unchecked(e1.center() + e2.center(),
                              MinkowskiFamilyShape(e1.shape(), e2.shape(), p));
}

}  // namespace bb

// The box hull of an ellipsoid, over which the set-membership family bounds the Lagrange
// remainder of a nonlinear map (set_predictor.h, observation_linearizer.h).
#pragma once

#include <algorithm>
#include <cmath>

#include "bb/core/linalg.h"

namespace bb::set_membership_internal {

// sqrt(diag P), the half-widths of the box hull of E(c, P). Negative round-off on a flat diagonal
// entry is clamped (the box is then thin, as the set is).
// Templated so a view of the shape (Eigen::Ref, Map) is read in place, never copied.
template <typename Shape, typename Widths>
void BoxHullHalfWidths(const Shape& p, Widths& delta) {
  for (Eigen::Index i = 0; i < p.rows(); ++i) delta(i) = std::sqrt(std::max(0.0, p(i, i)));
}

}  // namespace bb::set_membership_internal

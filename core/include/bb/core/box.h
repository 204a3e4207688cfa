// Axis-aligned boxes and their enclosing ellipsoids.
#pragma once

#include "bb/core/linalg.h"

namespace bb {

class Ellipsoid;

// {x : lower <= x <= upper}, componentwise. lower <= upper is an invariant (checked).
class Box {
 public:
  Box() = default;
  // Throws std::invalid_argument on mismatched sizes, non-finite bounds or lower > upper.
  Box(Vec lower, Vec upper);
  // The box c +- half_widths; half_widths must be >= 0.
  static Box Centered(const VecRef& center, const VecRef& half_widths);

  int dim() const { return static_cast<int>(lower_.size()); }
  const Vec& lower() const { return lower_; }
  const Vec& upper() const { return upper_; }
  Vec Center() const { return (lower_ + upper_) / 2; }
  Vec HalfWidths() const { return (upper_ - lower_) / 2; }

  // Componentwise, with an absolute slack of tol * max(1, |bound|).
  bool Contains(const VecRef& x, double tol = 1e-9) const;

  // The minimum-trace ellipsoid containing the box: the box is the Minkowski sum of its n axis
  // segments, and the k-term minimum-trace formula (derivations.md §1) gives
  // P = (sum_i q_i) diag(q_i). Degenerate (zero-width) axes stay degenerate.
  Ellipsoid MinTraceEnclosingEllipsoid() const;
  // The minimum-volume ellipsoid containing the box: P = n diag(q_i^2) (by symmetry the optimum
  // is axis-aligned through the vertices). Only full-dimensional if every q_i > 0.
  Ellipsoid MinVolumeEnclosingEllipsoid() const;

 private:
  Vec lower_;
  Vec upper_;
};

}  // namespace bb

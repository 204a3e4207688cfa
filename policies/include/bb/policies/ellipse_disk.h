// The exact ellipse-disk test of the shield: does the planar ellipse E(c, S) meet the closed disk
// of radius rho around h? They meet iff the Euclidean distance from h to E is at most rho. That
// distance comes from the secular equation core/containment.h already solves for containment
// (WithinDistanceOfAxisEllipsoid), after the closed-form eigendecomposition S = V diag(l) V^T:
// in the eigenbasis E is axis-aligned and the offset is z = V^T (h - c).
#pragma once

#include <Eigen/Dense>

namespace bb {

// An ellipse's shape in its eigenbasis, computed once and tested against many disks and centres
// (the shield's predicted shapes do not depend on the action).
struct PlanarEllipseForm {
  Eigen::Matrix2d axes = Eigen::Matrix2d::Identity();           // V: columns are the eigenvectors
  Eigen::Vector2d squared_semi_axes = Eigen::Vector2d::Zero();  // l >= 0 (round-off clipped)

  // From a symmetric PSD 2 x 2 shape; allocation-free.
  static PlanarEllipseForm FromShape(const Eigen::Matrix2d& shape);
  double max_squared_semi_axis() const { return squared_semi_axes.maxCoeff(); }
};

// True when E(center, form) meets the closed disk (disk_center, radius): the distance from the
// disk's centre to the ellipse is <= radius (a disk centre inside the ellipse has distance 0). A
// bounding-circle test settles the far cases; the rest is the exact secular-equation distance.
// Allocation-free.
bool EllipseMeetsDisk(const Eigen::Vector2d& center, const PlanarEllipseForm& form,
                      const Eigen::Vector2d& disk_center, double radius);

}  // namespace bb

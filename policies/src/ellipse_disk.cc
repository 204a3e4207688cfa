#include "bb/policies/ellipse_disk.h"

#include <algorithm>
#include <cmath>

#include "bb/core/containment.h"

namespace bb {

PlanarEllipseForm PlanarEllipseForm::FromShape(const Eigen::Matrix2d& shape) {
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig;
  eig.computeDirect(shape);
  PlanarEllipseForm form;
  form.axes = eig.eigenvectors();
  form.squared_semi_axes = eig.eigenvalues().cwiseMax(0.0);
  return form;
}

bool EllipseMeetsDisk(const Eigen::Vector2d& center, const PlanarEllipseForm& form,
                      const Eigen::Vector2d& disk_center, double radius) {
  const Eigen::Vector2d offset = disk_center - center;
  const double gap = offset.norm();
  // The ellipse lies in the circle of radius sqrt(l_max) around its centre.
  if (gap - std::sqrt(form.max_squared_semi_axis()) > radius) return false;
  const Eigen::Vector2d z = form.axes.transpose() * offset;
  return WithinDistanceOfAxisEllipsoid(z, form.squared_semi_axes, radius);
}

}  // namespace bb

// A twice-differentiable map g(x, u): R^n x R^m -> R^k with its Jacobian in x and a sound bound on
// its second derivatives over a box: what the extended set-membership filter needs to enclose the
// linearisation error (derivations.md §5; Scholte and Campbell 2003), and what EKF/UKF/PF need to
// propagate a state.
#pragma once

#include "bb/core/linalg.h"

namespace bb {

class SmoothMap {
 public:
  SmoothMap(int state_dim, int input_dim, int out_dim)
      : n_(state_dim), m_(input_dim), k_(out_dim) {}
  virtual ~SmoothMap() = default;

  int state_dim() const { return n_; }
  int input_dim() const { return m_; }  // 0 for an observation map h(x)
  int out_dim() const { return k_; }

  // Implementations must not allocate in the three calls below (estimators call them per step).
  // out (k entries) = g(x, u). u has input_dim() entries (empty for h).
  virtual void Evaluate(const VecRef& x, const VecRef& u, Eigen::Ref<Vec> out) const = 0;
  // jac (k x n) = dg/dx at (x, u).
  virtual void Jacobian(const VecRef& x, const VecRef& u, Eigen::Ref<Mat> jac) const = 0;
  // A sound entrywise bound on the Hessians over the box |x - center| <= delta (entrywise, u
  // fixed): for every such x and output i, |d^2 g_i / dx_j dx_k (x, u)| <= bound(i * n + j, k).
  // bound is (k n) x n. Analytic or by interval arithmetic (Boost.Interval), never by sampling;
  // may be +inf where no finite bound exists (the filter then reports a degenerate step rather
  // than a false set).
  virtual void HessianBound(const VecRef& center, const VecRef& delta, const VecRef& u,
                            Eigen::Ref<Mat> bound) const = 0;

 private:
  int n_;
  int m_;
  int k_;
};

// Half-widths of a box enclosing the linearisation remainder around `center` over the box
// |x - center| <= delta (entrywise): for every such x,
//   |g(x, u) - g(center, u) - J(center, u) (x - center)|_i <= out_i = 1/2 delta^T H_i delta,
// with H_i the Hessian bound over the box (Taylor with the Lagrange remainder: the segment from
// the centre to x stays in the box, so the bound at the intermediate point applies).
// `hessian_workspace` must be (k n) x n. Allocation-free.
void LinearizationRemainder(const SmoothMap& g, const VecRef& center, const VecRef& delta,
                            const VecRef& u, Eigen::Ref<Mat> hessian_workspace,
                            Eigen::Ref<Vec> out);

}  // namespace bb

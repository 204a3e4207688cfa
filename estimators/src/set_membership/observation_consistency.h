// A sound test that an observation contradicts a predicted set and the observation bound, for
// set-membership updates that do not intersect with the prior set themselves (sbm). Internal to
// bb_estimators.
#pragma once

#include <Eigen/Cholesky>

#include "bb/core/linalg.h"
#include "bb/core/noise_bound.h"

namespace bb {

// The linearised measurement y_lin = H x + v + r, with x in E(c, P), v in V (the declared box or
// ellipsoid) and |r_i| <= rho_i (the linearisation remainder; 0 for a linear h), is possible only
// if y_lin lies in H E(c, P) (+) V (+) box(rho). That set is convex, so y_lin is outside it exactly
// when some direction u separates them:
//   |u^T (y_lin - H c)| > sqrt(u^T H P H^T u) + h_V(u) + sum_i |u_i| rho_i,
// with the support function h_V(u) = sum_i |u_i| q_i of a box and sqrt(u^T R u) of E(0, R). Any u
// that satisfies it is a proof; none is needed for soundness. The test tries the p coordinate
// directions (what a row-by-row strip update sees) and, for p > 1, the direction
// u = (H P H^T + R_eff)^-1 (y_lin - H c), R_eff an ellipsoid containing V (+) box(rho): the normal
// of the level set of the Minkowski sum's outer ellipsoid through y_lin, where a point just outside
// in a correlated direction separates best.
//
// Round-off: the margin is widened by the slack of core's strip intersector (kRelSlack on the
// innovation and the widths, kFlatRoundoff on u^T H P H^T u; core/src/intersection_tolerances.h),
// so data exactly tangent to the set (boundary noise on a boundary state) are never declared
// impossible. Allocation-free after construction.
//
// ObservationConsistencyT<N> is the one implementation, with N the state dimension at compile
// time or Eigen::Dynamic (ObservationConsistency): a fixed N makes H P, H P H^T and H^T u
// fixed-size in n; p stays a run-time size.
template <int N>
class ObservationConsistencyT {
 public:
  using VecN = Eigen::Matrix<double, N, 1>;
  using MatN = Eigen::Matrix<double, N, N>;
  using MatPN = Eigen::Matrix<double, Eigen::Dynamic, N>;

  ObservationConsistencyT(int n, int p);

  // True when the data are proven impossible (see above) for the predicted set E(c, P). h is
  // p x n, y_lin and rho p entries, r_eff p x p symmetric PSD (used only to pick the direction).
  // Non-finite inputs prove nothing (false).
  bool ProvesInconsistent(const Eigen::Ref<const VecN>& c, const Eigen::Ref<const MatN>& p,
                          const Eigen::Ref<const MatPN>& h, const VecRef& y_lin,
                          const NoiseBound& noise, const VecRef& rho, const MatRef& r_eff);

 private:
  // The separation test along u, with the innovation d_, S = s_ and trace_p_ = tr P.
  bool Separates(const VecRef& u, const Eigen::Ref<const MatPN>& h, const VecRef& y_lin,
                 const NoiseBound& noise, const VecRef& rho);

  MatPN hp_;  // H P, p x n
  Mat s_;     // H P H^T, p x p
  Mat m_;     // H P H^T + R_eff (+ a regulariser)
  Vec d_;     // y_lin - H c
  Vec u_;     // a direction, p entries
  Vec su_;    // S u or R u
  VecN htu_;  // H^T u, n entries
  Vec abs_hc_;
  double trace_p_ = 0;
  Eigen::LLT<Mat> llt_;
};

extern template class ObservationConsistencyT<Eigen::Dynamic>;
extern template class ObservationConsistencyT<2>;
extern template class ObservationConsistencyT<3>;
extern template class ObservationConsistencyT<4>;
extern template class ObservationConsistencyT<6>;

using ObservationConsistency = ObservationConsistencyT<Eigen::Dynamic>;

}  // namespace bb

#include "observation_consistency.h"

#include <algorithm>
#include <cmath>

namespace bb {
namespace {

// The strip intersector's round-off allowances (derived in core/src/intersection_tolerances.h):
// a relative 1e-13 on the innovation and the widths (the innovation's round-off is at most
// ~(n + 1) eps / 2 (|y| + |H| |c|)), and 1e-13 |H^T u|^2 tr P on u^T H P H^T u. The same values, so
// sbm calls impossible exactly what a strip update would (up to the direction tried).
constexpr double kRelSlack = 1e-13;
constexpr double kFlatRoundoff = 1e-13;
// H P H^T + R_eff is made definite for the direction's solve by this fraction of its largest
// diagonal entry; it only changes which direction is tried.
constexpr double kDirectionRegularize = 1e-12;

}  // namespace

template <int N>
ObservationConsistencyT<N>::ObservationConsistencyT(int n, int p)
    : hp_(p, n), s_(p, p), m_(p, p), d_(p), u_(p), su_(p), htu_(n), abs_hc_(p), llt_(p) {}

template <int N>
bool ObservationConsistencyT<N>::Separates(const VecRef& u, const Eigen::Ref<const MatPN>& h,
                                           const VecRef& y_lin, const NoiseBound& noise,
                                           const VecRef& rho) {
  const double along = u.dot(d_);
  su_.noalias() = s_ * u;
  const double s = std::max(0.0, u.dot(su_));
  htu_.noalias() = h.transpose() * u;
  const double ds = kFlatRoundoff * htu_.squaredNorm() * std::max(0.0, trace_p_);
  const double sqrt_s = std::sqrt(s);
  const double flat_slack = ds > 0 ? ds / (std::sqrt(s + ds) + sqrt_s) : 0.0;
  double width = u.cwiseAbs().dot(rho);
  if (noise.is_box()) {
    width += u.cwiseAbs().dot(noise.half_widths());
  } else {
    su_.noalias() = noise.ellipsoid_shape() * u;
    width += std::sqrt(std::max(0.0, u.dot(su_)));
  }
  const double magnitudes = u.cwiseAbs().dot(y_lin.cwiseAbs()) + u.cwiseAbs().dot(abs_hc_);
  const double margin = sqrt_s + width + kRelSlack * (width + magnitudes + sqrt_s) + flat_slack;
  return std::isfinite(margin) && std::abs(along) > margin;
}

template <int N>
bool ObservationConsistencyT<N>::ProvesInconsistent(const Eigen::Ref<const VecN>& c,
                                                    const Eigen::Ref<const MatN>& p,
                                                    const Eigen::Ref<const MatPN>& h,
                                                    const VecRef& y_lin, const NoiseBound& noise,
                                                    const VecRef& rho, const MatRef& r_eff) {
  if (!c.allFinite() || !p.allFinite() || !y_lin.allFinite() || !rho.allFinite()) return false;
  d_ = y_lin;
  d_.noalias() -= h * c;
  // |H| |c| by columns (a product with cwiseAbs() operands would evaluate them into temporaries).
  abs_hc_.setZero();
  for (Eigen::Index j = 0; j < h.cols(); ++j) {
    for (Eigen::Index i = 0; i < h.rows(); ++i) abs_hc_(i) += std::abs(h(i, j) * c(j));
  }
  trace_p_ = p.trace();
  hp_.noalias() = h * p;
  s_.noalias() = hp_ * h.transpose();
  const Eigen::Index rows = h.rows();
  for (Eigen::Index i = 0; i < rows; ++i) {
    u_.setZero();
    u_(i) = 1;
    if (Separates(u_, h, y_lin, noise, rho)) return true;
  }
  if (rows == 1) return false;
  m_ = s_ + r_eff;
  const double scale = m_.diagonal().maxCoeff();
  if (!(scale > 0) || !std::isfinite(scale)) return false;
  m_.diagonal().array() += kDirectionRegularize * scale;
  llt_.compute(m_);
  if (llt_.info() != Eigen::Success) return false;
  u_ = d_;
  llt_.solveInPlace(u_);
  const double norm = u_.lpNorm<Eigen::Infinity>();
  if (!(norm > 0) || !std::isfinite(norm)) return false;
  u_ /= norm;  // every term is homogeneous in u: only its direction matters
  return Separates(u_, h, y_lin, noise, rho);
}

template class ObservationConsistencyT<Eigen::Dynamic>;
template class ObservationConsistencyT<2>;
template class ObservationConsistencyT<3>;
template class ObservationConsistencyT<4>;
template class ObservationConsistencyT<6>;

}  // namespace bb

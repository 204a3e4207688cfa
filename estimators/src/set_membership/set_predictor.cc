// SetPredictor (derivations.md §1 and §5; Scholte and Campbell 2003).
#include "bb/estimators/set_membership/set_predictor.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "bb/core/containment.h"
#include "box_hull.h"

namespace bb {
namespace {

using set_membership_internal::BoxHullHalfWidths;

// The outcome of a prediction: the checks documented on SetPredictorT::Predict.
template <typename Center, typename Shape>
StepStatus PredictedHealth(const Center& center, const Shape& shape) {
  if (!center.allFinite() || !shape.allFinite()) return StepStatus::kDegenerate;
  if (!(shape.trace() > 0)) return StepStatus::kDegenerate;
  return StepStatus::kOk;
}

// The minimum-trace bound of core (+) W (+) the axis segments rho_j e_j (the remainder and the
// rounding cover), the closed form that MinkowskiSumBuilder::Finish computes for these terms
// (derivations.md §1), fused into one symmetric pass: P = s (core / s_0 + sum_i W_i / s_i),
// s_i = sqrt(tr W_i), s = sum_i s_i, with a box as its n axis segments (s_i = q_i,
// W_i / s_i = q_i e_i e_i^T) or Q as one term. Terms of zero trace are skipped (their weight is
// zero and they add nothing).
// Internal linkage and one call site per instantiation, so it is inlined into Predict.
template <int N>
void FusedMinTraceSum(const Eigen::Matrix<double, N, N>& core, bool box,
                      const Eigen::Matrix<double, N, 1>& widths,
                      const Eigen::Matrix<double, N, N>& shape,
                      const Eigen::Matrix<double, N, 1>& segments,
                      Eigen::Ref<Eigen::Matrix<double, N, N>> p) {
  const Eigen::Index n = p.rows();
  const double s0 = std::sqrt(std::max(0.0, core.trace()));
  const double s_noise = box ? widths.sum() : std::sqrt(std::max(0.0, shape.trace()));
  const double total = s0 + s_noise + segments.sum();
  const double w0 = s0 > 0 ? total / s0 : 0.0;
  const double w1 = s_noise > 0 ? (box ? total : total / s_noise) : 0.0;
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = j; i < n; ++i) {
      double value = w0 * 0.5 * (core(i, j) + core(j, i));
      if (!box) value += w1 * shape(i, j);
      p(i, j) = value;
      p(j, i) = value;
    }
    if (box) p(j, j) += w1 * widths(j);
    // Each axis segment rho_j e_j has sqrt(trace) rho_j and adds total * rho_j to P_jj.
    p(j, j) += total * segments(j);
  }
}

// w_max: the largest |w_i| over W (a box's half-widths, sqrt(Q_ii) for an ellipsoid).
Vec NoiseMagnitudes(const NoiseBound& noise) {
  if (noise.is_box()) return noise.half_widths();
  return noise.ellipsoid_shape().diagonal().cwiseMax(0.0).cwiseSqrt();
}

// A fixed-size instance takes a linear model of its own dimension only (set_predictor.h).
template <int N>
const SystemModel& CheckedForInstance(const SystemModel& model) {
  if constexpr (N != Eigen::Dynamic) {
    if (model.state_dim() != N || model.dynamics != nullptr) {
      throw std::invalid_argument(
          fmt::format("SetPredictorT<{}>: needs a linear model with n = {} (got n = {}{})", N, N,
                      model.state_dim(), model.dynamics != nullptr ? ", nonlinear" : ""));
    }
  }
  return model;
}

}  // namespace

template <int N>
SetPredictorT<N>::SetPredictorT(const SystemModel& model, SetCriterion criterion,
                                int det_iterations)
    : criterion_(criterion),
      a_(CheckedForInstance<N>(model).linear.A),
      b_(model.linear.B),
      abs_a_(model.linear.A.cwiseAbs()),
      abs_b_(model.linear.B.cwiseAbs()),
      abs_u_(model.input_dim()),
      noise_max_(NoiseMagnitudes(model.process_noise())),
      rounding_gamma_(4 * RoundoffGamma(model.state_dim() + model.input_dim() + 2)),
      dynamics_(model.dynamics),
      process_box_(model.process_noise().is_box()),
      process_widths_(model.process_noise().half_widths()),
      process_shape_(model.process_noise().ellipsoid_shape()),
      // Terms: J P J^T and an ellipsoidal W (2 shapes); the n axis segments of a box W and the n
      // of the remainder box plus the rounding cover (2 n segments).
      builder_(model.state_dim(), 2, 2 * model.state_dim(), det_iterations),
      center_tmp_(model.state_dim()),
      jac_(model.linear.A),
      jp_(model.state_dim(), model.state_dim()),
      core_(model.state_dim(), model.state_dim()),
      delta_(VecN::Zero(model.state_dim())),
      remainder_(VecN::Zero(model.state_dim())),
      rounding_(VecN::Zero(model.state_dim())),
      segments_(VecN::Zero(model.state_dim())),
      hessian_(model.dynamics ? model.state_dim() * model.state_dim() : 0, model.state_dim()) {}

template <int N>
StepStatus SetPredictorT<N>::Predict(Ellipsoid& set, const VecRef& u) {
  return Predict(set.mutable_center(), set.mutable_shape(), u);
}

template <int N>
StepStatus SetPredictorT<N>::Predict(Eigen::Ref<VecN> c, Eigen::Ref<MatN> p, const VecRef& u) {
  const Eigen::Index n = c.size();
  const bool nonlinear = dynamics_ != nullptr;
  // Everything at the prior (c, P) first, then overwrite the set.
  BoxHullHalfWidths(p, delta_);
  if (!nonlinear) {
    center_tmp_.noalias() = a_ * c;
    if (b_.cols() > 0) center_tmp_.noalias() += b_ * u;
  } else if constexpr (N == Eigen::Dynamic) {
    LinearizationRemainder(*dynamics_, c, delta_, u, hessian_, remainder_);
    if (!remainder_.allFinite()) {
      // No finite bound on the linearisation error: a set that contains nothing (documented),
      // never a finite set that could pass for a bound.
      p.setConstant(std::numeric_limits<double>::infinity());
      return StepStatus::kDegenerate;
    }
    dynamics_->Jacobian(c, u, jac_);
    dynamics_->Evaluate(c, u, center_tmp_);
  }
  // The rounding cover (set_predictor.h): |x| <= |c| + delta for every x in E(c, P).
  delta_ += c.cwiseAbs();
  if (!nonlinear) {
    rounding_.noalias() = abs_a_ * delta_;
    if (b_.cols() > 0) {
      abs_u_ = u.cwiseAbs();
      rounding_.noalias() += abs_b_ * abs_u_;
    }
  } else {
    jp_ = jac_.cwiseAbs();
    rounding_.noalias() = jp_ * delta_;
    rounding_ += center_tmp_.cwiseAbs();
  }
  rounding_ = rounding_gamma_ * (rounding_ + noise_max_);
  segments_ = remainder_ + rounding_;  // the remainder is zero on the linear path
  c = center_tmp_;
  // J = A on the linear path: one product code for both (the linear path is the common case and
  // must stay as fast as a plain A P A^T).
  const MatN& j = nonlinear ? jac_ : a_;
  if constexpr (N != Eigen::Dynamic) {
    // A local copy gives the product compile-time strides (the view's are run-time): unrolled.
    const MatN prior = p;
    jp_.noalias() = j * prior;
  } else {
    jp_.noalias() = j * p;
  }
  core_.noalias() = jp_ * j.transpose();
  if (criterion_ == SetCriterion::kMinTrace) {
    FusedMinTraceSum<N>(core_, process_box_, process_widths_, process_shape_, segments_, p);
  } else {
    builder_.Clear();
    builder_.AddShape(core_);
    for (Eigen::Index i = 0; i < n; ++i) {
      builder_.AddAxisSegment(static_cast<int>(i), segments_(i));
    }
    if (process_box_) {
      // A box is the sum of its axis segments, never a ball (derivations.md §1).
      for (Eigen::Index i = 0; i < n; ++i) {
        builder_.AddAxisSegment(static_cast<int>(i), process_widths_(i));
      }
    } else {
      builder_.AddShape(process_shape_);
    }
    builder_.Finish(criterion_, p);
  }
  return PredictedHealth(c, p);
}

template class SetPredictorT<Eigen::Dynamic>;
template class SetPredictorT<2>;
template class SetPredictorT<3>;
template class SetPredictorT<4>;
template class SetPredictorT<6>;

}  // namespace bb

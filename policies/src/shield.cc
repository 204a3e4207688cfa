#include "bb/policies/shield.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "bb/core/error.h"
#include "bb/policies/action_shaping.h"

namespace bb {
namespace {

constexpr const char* kWhere = "shield";

const SystemModel& CheckedModel(const SystemModel& model) {
  if (!model.is_linear()) {
    throw InputError(kWhere, "needs a linear model (its predicted sets are A E (+) B u (+) W)");
  }
  if (model.input_dim() != 2) {
    throw InputError(kWhere, fmt::format("steers in the plane: needs a 2-component input, the "
                                         "model has {}",
                                         model.input_dim()));
  }
  return model;
}

// The candidate lattice over the action space (see shield.h), one column per candidate.
Mat CandidateLattice(const ActionSpace& actions, int grid) {
  std::vector<Eigen::Vector2d> points;
  const double step = 2.0 / (grid - 1);
  auto coordinate = [&](int i) { return i == grid - 1 ? 1.0 : -1.0 + step * i; };
  const Eigen::Vector2d half = actions.kind == ActionSpace::Kind::kBox
                                   ? Eigen::Vector2d(actions.half_widths.head<2>())
                                   : Eigen::Vector2d::Constant(actions.radius);
  for (int i = 0; i < grid; ++i) {
    for (int j = 0; j < grid; ++j) {
      const Eigen::Vector2d p(half(0) * coordinate(i), half(1) * coordinate(j));
      if (actions.kind == ActionSpace::Kind::kNormBall && p.norm() > actions.radius) continue;
      points.push_back(p);
    }
  }
  if (actions.kind == ActionSpace::Kind::kNormBall) {
    const int ring = 4 * (grid - 1);
    for (int k = 0; k < ring; ++k) {
      const double angle = 2 * std::numbers::pi * k / ring;
      points.emplace_back(actions.radius * std::cos(angle), actions.radius * std::sin(angle));
    }
  }
  Mat out(2, static_cast<Eigen::Index>(points.size()) + 1);
  for (std::size_t k = 0; k < points.size(); ++k) out.col(static_cast<Eigen::Index>(k)) = points[k];
  out.col(out.cols() - 1).setZero();  // the braking input, filled at each step
  return out;
}

}  // namespace

Shield::Shield(std::unique_ptr<Policy> inner, const SystemModel& model,
               const ShieldOptions& options)
    : Policy("shield"),
      inner_(std::move(inner)),
      options_(options),
      a_(CheckedModel(model).linear.A),
      b_(model.linear.B),
      noise_(model.process_noise()),
      n_(model.state_dim()),
      m_(model.input_dim()),
      horizon_(options.max_brake_steps + 1),
      // At most one shape (A P A^T), plus the noise: a shape or n axis segments.
      builder_(model.state_dim(), 2, model.state_dim()) {
  if (!inner_) throw std::invalid_argument("Shield: no policy to wrap");
  if (options.grid < 2 || options.max_brake_steps < 0 || !(options.margin >= 0) ||
      !std::isfinite(options.margin)) {
    throw std::invalid_argument(fmt::format("Shield: grid = {}, max_brake_steps = {}, margin = {}",
                                            options.grid, options.max_brake_steps, options.margin));
  }
  shapes_.assign(static_cast<std::size_t>(horizon_) + 1, Mat::Zero(n_, n_));
  forms_.assign(static_cast<std::size_t>(horizon_) + 1, PlanarEllipseForm{});
  drifted_shape_.resize(n_, n_);
  product_.resize(n_, n_);
  plan_inputs_ = Mat::Zero(m_, horizon_);
  tail_ = Mat::Zero(m_, horizon_);
  centre_.resize(n_);
  drifted_.resize(n_);
  proposed_input_.resize(m_);
  input_.resize(m_);
}

void Shield::DoReset(const ControlContext& context, const PolicySources& sources) {
  const PlanarLayout& layout = context.layout;
  if (!sources.belief) {
    throw InputError(kWhere, "needs an estimator whose belief is a set; no estimator runs");
  }
  if (sources.state_dim != n_) {
    throw InputError(kWhere,
                     fmt::format("the model has {} states, the task {}", n_, sources.state_dim));
  }
  if (context.actions.dim != m_) {
    throw InputError(kWhere, fmt::format("the model has {} inputs, the task's action space {}", m_,
                                         context.actions.dim));
  }
  auto inside = [&](int index) { return index >= 0 && index + 1 < n_; };
  if (!inside(layout.position) || (layout.velocity >= 0 && !inside(layout.velocity))) {
    throw InputError(kWhere, fmt::format("the planar layout (position {}, velocity {}) is outside "
                                         "the {}-dimensional state",
                                         layout.position, layout.velocity, n_));
  }
  position_ = layout.position;
  velocity_ = layout.velocity;
  if (velocity_ >= 0) {
    const Eigen::Matrix2d bv = b_.block<2, 2>(velocity_, 0);
    // The braking input needs B_v invertible; a relative pivot of 1e-12 is a numerically
    // singular matrix (an input that cannot steer both velocity components).
    Eigen::FullPivLU<Eigen::Matrix2d> lu(bv);
    lu.setThreshold(1e-12);
    if (!lu.isInvertible()) {
      throw InputError(kWhere,
                       "the input cannot set both velocity components (B's velocity rows "
                       "are singular), so the robot has no braking input");
    }
    velocity_input_inverse_ = lu.inverse();
  }
  candidates_ = CandidateLattice(context.actions, options_.grid);
  distances_.resize(candidates_.cols());
  order_.resize(static_cast<std::size_t>(candidates_.cols()));
  inner_->Reset(context, sources);
  interventions_ = 0;
  infeasible_steps_ = 0;
  last_ = {};
  plan_length_ = 0;
  tail_length_ = 0;
  tail_next_ = 0;
}

void Shield::EnsureShapes(int j) {
  for (; shapes_ready_ < j; ++shapes_ready_) {
    const Mat& previous = shapes_[static_cast<std::size_t>(shapes_ready_)];
    product_.noalias() = a_ * previous;
    drifted_shape_.noalias() = product_ * a_.transpose();
    builder_.Clear();
    builder_.AddShape(drifted_shape_);
    if (noise_.is_box()) {
      for (int i = 0; i < n_; ++i) builder_.AddAxisSegment(i, noise_.half_widths()(i));
    } else {
      builder_.AddShape(noise_.ellipsoid_shape());
    }
    Mat& next = shapes_[static_cast<std::size_t>(shapes_ready_) + 1];
    builder_.Finish(SetCriterion::kMinTrace, next);
    PlanarEllipseForm form = PlanarEllipseForm::FromShape(next.block<2, 2>(position_, position_));
    form.squared_semi_axes *= 1 + kShieldMargin;
    forms_[static_cast<std::size_t>(shapes_ready_) + 1] = form;
  }
}

bool Shield::ClearOfHazards(const ControlContext& context, int j, const Vec& c) {
  EnsureShapes(j);
  const PlanarEllipseForm& form = forms_[static_cast<std::size_t>(j)];
  const Eigen::Vector2d centre = c.segment<2>(position_);
  for (const Disk& hazard : context.hazards) {
    const Eigen::Vector2d h = hazard.center.head<2>();
    const double buffered = hazard.radius + active_margin_;
    const double radius = buffered + kShieldMargin * (buffered + centre.lpNorm<Eigen::Infinity>() +
                                                      h.lpNorm<Eigen::Infinity>());
    if (EllipseMeetsDisk(centre, form, h, radius)) return false;
  }
  return true;
}

bool Shield::BrakeInput(const ControlContext& context, const Vec& c, Eigen::Ref<Vec> out) {
  if (velocity_ < 0) {
    out.setZero();
    return false;
  }
  drifted_.noalias() = a_ * c;
  const Eigen::Vector2d wanted = -velocity_input_inverse_ * drifted_.segment<2>(velocity_);
  out = wanted;
  ClampIntoActionSpace(context.actions, out);
  return out(0) != wanted(0) || out(1) != wanted(1);
}

bool Shield::Admissible(const ControlContext& context, const Vec& c0, const VecRef& u) {
  plan_length_ = 0;
  centre_.noalias() = a_ * c0;
  centre_.noalias() += b_ * u;
  plan_inputs_.col(0) = u;
  if (!ClearOfHazards(context, 1, centre_)) return false;
  int length = 1;
  if (velocity_ >= 0) {
    for (bool braking = true; braking;) {
      if (length >= horizon_) return false;  // not stopped within max_brake_steps
      braking = BrakeInput(context, centre_, input_);
      drifted_.noalias() = a_ * centre_;
      centre_ = drifted_;
      centre_.noalias() += b_ * input_;
      plan_inputs_.col(length) = input_;
      ++length;
      if (!ClearOfHazards(context, length, centre_)) return false;
    }
  }
  plan_length_ = length;
  return true;
}

void Shield::DoAct(const PolicyInput& input, Rng& rng, Eigen::Ref<Vec> action) {
  const ControlContext& context = *input.context;
  inner_->Act(input, rng, action);
  last_ = {};
  plan_length_ = 0;
  const Ellipsoid& set = input.belief->set;
  if (context.hazards.empty()) return;
  if (set.dim() != n_) throw std::invalid_argument("shield: the belief has the wrong dimension");
  const bool finite = set.center().allFinite() && set.shape().allFinite();
  shapes_[0] = set.shape();
  shapes_ready_ = 0;
  context.actions.Apply(action, proposed_input_);
  const bool proposal_finite = proposed_input_.allFinite();
  const Eigen::Index brake = candidates_.cols() - 1;
  if (finite) {
    BrakeInput(context, set.center(), candidates_.col(brake));
    bool ordered = false;
    // With a margin, the search runs first against the buffered hazards, then against the
    // hazards themselves: the buffer keeps the robot away from the edge, and only the hazards
    // decide feasibility.
    for (const double margin : {options_.margin, 0.0}) {
      active_margin_ = margin;
      if (proposal_finite && Admissible(context, set.center(), proposed_input_)) {
        KeepTail();
        return;
      }
      if (!ordered) {
        if (!proposal_finite) proposed_input_.setZero();  // order by the norm then
        for (Eigen::Index k = 0; k < candidates_.cols(); ++k) {
          distances_(k) = (candidates_.col(k) - proposed_input_).squaredNorm();
          order_[static_cast<std::size_t>(k)] = static_cast<int>(k);
        }
        std::sort(order_.begin(), order_.end(), [&](int a, int b) {
          return distances_(a) < distances_(b) || (distances_(a) == distances_(b) && a < b);
        });
        ordered = true;
      }
      for (int k : order_) {
        if (Admissible(context, set.center(), candidates_.col(k))) {
          last_.changed = true;
          ++interventions_;
          action = candidates_.col(k);
          KeepTail();
          return;
        }
      }
      if (options_.margin == 0) break;
    }
  } else {
    // A non-finite belief says nothing about where the robot is: no plan can be certified, and
    // with no velocity to cancel the brake is the zero input.
    candidates_.col(brake).setZero();
  }
  plan_length_ = 0;
  last_.changed = true;
  last_.infeasible = true;
  ++interventions_;
  ++infeasible_steps_;
  if (tail_next_ < tail_length_) {
    last_.from_plan = true;
    action = tail_.col(tail_next_++);
    return;
  }
  action = finite ? candidates_.col(Retreat(context, set.center())) : candidates_.col(brake);
}

Eigen::Index Shield::Retreat(const ControlContext& context, const Vec& c0) {
  // The candidate whose next predicted centre is farthest outside the nearest hazard: nothing is
  // certified any more, and braking in place would leave the robot where its set meets a hazard,
  // at the mercy of the noise; moving away makes room for a certified plan again.
  drifted_.noalias() = a_ * c0;
  Eigen::Index best = candidates_.cols() - 1;  // the brake, if no candidate is better
  double best_clearance = -std::numeric_limits<double>::infinity();
  for (Eigen::Index k = 0; k < candidates_.cols(); ++k) {
    centre_ = drifted_;
    centre_.noalias() += b_ * candidates_.col(k);
    const Eigen::Vector2d p = centre_.segment<2>(position_);
    double clearance = std::numeric_limits<double>::infinity();
    for (const Disk& hazard : context.hazards) {
      clearance = std::min(clearance, (p - hazard.center.head<2>()).norm() - hazard.radius);
    }
    if (clearance > best_clearance) {
      best_clearance = clearance;
      best = k;
    }
  }
  return best;
}

void Shield::KeepTail() {
  tail_length_ = plan_length_ - 1;
  tail_next_ = 0;
  if (tail_length_ > 0) tail_.leftCols(tail_length_) = plan_inputs_.middleCols(1, tail_length_);
}

std::vector<ParamSpec> ShieldParams() {
  return {
      ParamSpec::Int("grid", 21, 2, 201,
                     "candidate lattice points per action axis (grid^2 candidates, odd: 0 is one)"),
      ParamSpec::Double("margin", 0, 0, 1e6,
                        "added to every hazard's radius in the check (a buffer against the "
                        "belief set's step-to-step size changes)"),
      ParamSpec::Int("max_brake_steps", 100, 0, 10000,
                     "a plan whose centre has not stopped after this many braking steps is not "
                     "admissible"),
  };
}

std::string_view ShieldDescription() {
  return "wraps a policy: the admissible action closest to its proposal, admissible = the "
         "belief's predicted sets (the step, then braking to a stop) meet no hazard";
}

std::unique_ptr<Shield> MakeShield(std::unique_ptr<Policy> inner, const SystemModel& model,
                                   const RawParams& raw) {
  const ParamValues params = ParamValues::Parse(ShieldParams(), raw, kWhere);
  ShieldOptions options;
  options.grid = static_cast<int>(params.GetInt("grid"));
  options.max_brake_steps = static_cast<int>(params.GetInt("max_brake_steps"));
  options.margin = params.GetDouble("margin");
  return std::make_unique<Shield>(std::move(inner), model, options);
}

}  // namespace bb

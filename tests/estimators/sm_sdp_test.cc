// sm-sdp against its contract (docs/estimators/sm-sdp.md): on random linear single steps the
// null-space form is never looser in trace than sm-ellipsoid from the same prior, the gain form
// never tighter than the null-space form, and the set contains points of the true (predicted
// (+) noise) ∩ measurement set sampled on its boundary; the first (update-only) step; the
// scalar closed-form optima; the fallback to sm-ellipsoid (forced through the solver's iteration
// limit and through the verification) and the recovery from inconsistent data.
#include "bb/estimators/set_membership/sm_sdp.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "bb/core/error.h"
#include "bb/core/random.h"
#include "bb/estimators/registry.h"
#include "bb/estimators/set_membership/sm_ellipsoid.h"
#include "support/random_matrices.h"

namespace bb {
namespace {

// One sm-sdp step is an interior-point solution: its trace is above the SDP optimum by SDPA's
// relative duality gap (tolerance 1e-7) plus the verification's inflation (max_inflation 1e-6),
// so comparisons of traces allow a relative 1e-5.
constexpr double kTraceTol = 1e-5;

const Registry& TestRegistry() {
  static const Registry registry = [] {
    Registry r;
    RegisterSmEllipsoid(r);
    RegisterSmSdp(r);
    // The declared ranges stop where the solver still works; the fallback tests below need values
    // beyond them (1 iteration, no inflation allowed), so they use sm-sdp's own factory under a
    // copy of its entry whose lower ends are widened.
    EstimatorInfo forced = r.Info("sm-sdp");
    forced.name = "sm-sdp-forced";
    for (ParamSpec& spec : forced.params) {
      if (spec.name == "max_iterations" || spec.name == "max_inflation") spec.min = 0;
    }
    r.Add(std::move(forced));
    return r;
  }();
  return registry;
}

using ::bb::testing::RandomGaussian;
using ::bb::testing::SymmetricSquareRoot;

// A point of a bound given by its factor G (box: G = diag(q)): on the boundary (a vertex for a
// box, the sphere for an ellipsoid) or uniform inside.
Vec NoisePoint(Rng& rng, const NoiseBound& bound, const Mat& factor, bool extreme) {
  const int d = bound.dim();
  if (bound.is_box()) {
    Vec r(d);
    for (int i = 0; i < d; ++i) {
      r(i) = extreme ? (Uniform(rng, 0, 1) < 0.5 ? -1.0 : 1.0) : Uniform(rng, -1, 1);
    }
    return factor * r;
  }
  return factor * (extreme ? UniformOnSphere(rng, d) : UniformInBall(rng, d));
}

// A random single step: model, prior set, input, and an observation y = C x+ + v of a true
// x+ = A x + B u + w with x in the prior and w, v at extreme points of their bounds.
struct StepCase {
  LinearModel model;
  Ellipsoid prior;
  Vec u;
  Vec y;
  Vec truth;
  Mat prior_factor;
  Mat process_factor;
  Mat obs_factor;
};

StepCase RandomStep(Rng& rng, int n, bool box) {
  StepCase sc;
  LinearModel& m = sc.model;
  const int p = 1 + n / 3;
  m.A = RandomGaussian(rng, n, n) * (0.9 / std::sqrt(static_cast<double>(n)));
  m.B = RandomGaussian(rng, n, 1);
  m.C = RandomGaussian(rng, p, n);
  if (box) {
    Vec q(n);
    for (int i = 0; i < n; ++i) q(i) = Uniform(rng, 0.05, 0.5);
    m.process_noise = NoiseBound::MakeBox(q);
    Vec r(p);
    for (int i = 0; i < p; ++i) r(i) = Uniform(rng, 0.2, 1.0);
    m.observation_noise = NoiseBound::MakeBox(r);
  } else {
    const Mat g = RandomGaussian(rng, n, n) * 0.2;
    m.process_noise = NoiseBound::MakeEllipsoid(g * g.transpose());
    const Mat h = RandomGaussian(rng, p, p) * 0.5;
    m.observation_noise = NoiseBound::MakeEllipsoid(h * h.transpose() + 0.1 * Mat::Identity(p, p));
  }
  const Mat f = RandomGaussian(rng, n, n) / std::sqrt(static_cast<double>(n));
  sc.prior = Ellipsoid(RandomGaussian(rng, n, 1), f * f.transpose() + 0.05 * Mat::Identity(n, n));
  m.initial_set = sc.prior;
  sc.u = RandomGaussian(rng, 1, 1);
  sc.prior_factor = SymmetricSquareRoot(sc.prior.shape());
  sc.process_factor = box ? Mat(m.process_noise.half_widths().asDiagonal())
                          : SymmetricSquareRoot(m.process_noise.ellipsoid_shape());
  sc.obs_factor = box ? Mat(m.observation_noise.half_widths().asDiagonal())
                      : SymmetricSquareRoot(m.observation_noise.ellipsoid_shape());
  const Vec x = sc.prior.center() + sc.prior_factor * UniformInBall(rng, n);
  sc.truth = m.A * x + m.B * sc.u + NoisePoint(rng, m.process_noise, sc.process_factor, true);
  sc.y = m.C * sc.truth + NoisePoint(rng, m.observation_noise, sc.obs_factor, true);
  return sc;
}

// Points of the true set {A x + B u + w : x in prior, w in W, y - C (A x + B u + w) in V}:
// the truth, prediction points (z on the sphere or inside, w extreme or inside) that the
// measurement accepts, and points on the measurement boundary found by bisection between an
// accepted point and a rejected one (the gauge of the residual is convex along the segment).
std::vector<Vec> TrueSetPoints(Rng& rng, const StepCase& sc, bool predict, int tries) {
  const LinearModel& m = sc.model;
  const int n = m.state_dim();
  const auto predicted = [&](const Vec& z, const Vec& w) -> Vec {
    if (!predict) return sc.prior.center() + sc.prior_factor * z;
    return m.A * (sc.prior.center() + sc.prior_factor * z) + m.B * sc.u + w;
  };
  const auto gauge = [&](const Vec& x) { return m.observation_noise.Gauge(sc.y - m.C * x); };
  std::vector<Vec> points = {sc.truth};
  std::vector<Vec> rejected;
  for (int k = 0; k < tries; ++k) {
    const bool extreme = Uniform(rng, 0, 1) < 0.5;
    const Vec z = extreme ? UniformOnSphere(rng, n) : UniformInBall(rng, n);
    const Vec w =
        predict ? NoisePoint(rng, m.process_noise, sc.process_factor, extreme) : Vec::Zero(n);
    const Vec x = predicted(z, w);
    if (gauge(x) <= 1.0) {
      points.push_back(x);
    } else {
      rejected.push_back(x);
    }
  }
  const std::size_t accepted = points.size();
  for (std::size_t k = 0; k < rejected.size() && k < 4 * accepted; ++k) {
    const Vec& inside = points[k % accepted];
    const Vec& outside = rejected[k];
    double lo = 0;
    double hi = 1;
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (gauge(inside + mid * (outside - inside)) <= 1.0 ? lo : hi) = mid;
    }
    points.push_back(inside + lo * (outside - inside));
  }
  return points;
}

struct StepResult {
  Ellipsoid set;
  StepStatus status;
};

// One step from the case's prior: Predict(u) then Update(y) (or Update(y) alone).
StepResult RunStep(const StepCase& sc, const std::string& name, const RawParams& params,
                   bool predict) {
  auto estimator = TestRegistry().Create(name, sc.model, params);
  estimator->Reset(sc.prior);
  if (predict) estimator->Predict(sc.u);
  const StepStatus status = estimator->Update(sc.y);
  return {estimator->belief().set, status};
}

struct StepSweep {
  int n;
  bool box;
};

class SmSdpSingleStep : public ::testing::TestWithParam<StepSweep> {};

// The properties of derivations.md §4 on random steps: null-space form <= sm-ellipsoid (the
// sm-ellipsoid set is a feasible point of the same SDP), gain form >= null-space form (a gain
// certificate restricted to null(Gamma) is a null-space one), both sound.
TEST_P(SmSdpSingleStep, TighterThanSmEllipsoidAndSound) {
  const StepSweep& sweep = GetParam();
  constexpr int kCases = 4;
  int checked_points = 0;
  double best_ratio = 1;
  for (int k = 0; k < kCases; ++k) {
    Rng rng = MakeRng(31, {static_cast<std::uint64_t>(sweep.n), sweep.box ? 1u : 0u,
                           static_cast<std::uint64_t>(k)});
    const StepCase sc = RandomStep(rng, sweep.n, sweep.box);
    const StepResult sdp = RunStep(sc, "sm-sdp", {}, true);
    const StepResult gain = RunStep(sc, "sm-sdp", {{"form", "gain"}}, true);
    const StepResult ell = RunStep(sc, "sm-ellipsoid", {}, true);
    ASSERT_EQ(ell.status, StepStatus::kOk);
    ASSERT_EQ(sdp.status, StepStatus::kOk) << "case " << k;
    ASSERT_EQ(gain.status, StepStatus::kOk) << "case " << k;
    // Exactly: the null-space step publishes the smaller of its SDP set and sm-ellipsoid's.
    EXPECT_LE(sdp.set.Trace(), ell.set.Trace()) << "case " << k;
    EXPECT_GE(gain.set.Trace(), sdp.set.Trace() * (1 - kTraceTol)) << "case " << k;
    best_ratio = std::min(best_ratio, sdp.set.Trace() / ell.set.Trace());
    for (const Vec& x : TrueSetPoints(rng, sc, true, 400)) {
      EXPECT_TRUE(sdp.set.Contains(x))
          << "case " << k << " distance " << sdp.set.NormalizedDistance(x);
      EXPECT_TRUE(gain.set.Contains(x))
          << "case " << k << " distance " << gain.set.NormalizedDistance(x);
      ++checked_points;
    }
  }
  // Not vacuous: the sampler found many points of the true set, and for n >= 3 the joint SDP is
  // strictly tighter than the sequential bound in some case.
  EXPECT_GT(checked_points, 20 * kCases);
  if (sweep.n >= 3) {
    EXPECT_LT(best_ratio, 0.9999);
  }
}

// The first measurement has no prediction before it: the update-only SDP (no r, F = E).
TEST_P(SmSdpSingleStep, FirstMeasurementIsAnUpdateOnlyStep) {
  const StepSweep& sweep = GetParam();
  for (int k = 0; k < 2; ++k) {
    Rng rng = MakeRng(32, {static_cast<std::uint64_t>(sweep.n), sweep.box ? 1u : 0u,
                           static_cast<std::uint64_t>(k)});
    StepCase sc = RandomStep(rng, sweep.n, sweep.box);
    // Re-draw the truth inside the prior (no prediction) and its observation.
    sc.truth = sc.prior.center() + sc.prior_factor * UniformInBall(rng, sweep.n);
    sc.y = sc.model.C * sc.truth + NoisePoint(rng, sc.model.observation_noise, sc.obs_factor, true);
    const StepResult sdp = RunStep(sc, "sm-sdp", {}, false);
    const StepResult ell = RunStep(sc, "sm-ellipsoid", {}, false);
    ASSERT_EQ(sdp.status, StepStatus::kOk);
    EXPECT_LE(sdp.set.Trace(), ell.set.Trace() * (1 + kTraceTol));
    EXPECT_LE(sdp.set.Trace(), sc.prior.Trace() * (1 + kTraceTol));
    for (const Vec& x : TrueSetPoints(rng, sc, false, 300)) {
      EXPECT_TRUE(sdp.set.Contains(x)) << "distance " << sdp.set.NormalizedDistance(x);
    }
  }
}

std::vector<StepSweep> Sweeps() {
  std::vector<StepSweep> out;
  for (int n = 2; n <= 6; ++n) {
    out.push_back({n, true});
    out.push_back({n, false});
  }
  return out;
}

INSTANTIATE_TEST_SUITE_P(RandomSteps, SmSdpSingleStep, ::testing::ValuesIn(Sweeps()),
                         [](const ::testing::TestParamInfo<StepSweep>& param_info) {
                           return "n" + std::to_string(param_info.param.n) +
                                  (param_info.param.box ? "_box" : "_ellipsoid");
                         });

// A sloppy solver answer is still sound: with SDPA's tolerance at 1e-3 and any inflation
// accepted, the verification alone has to make the set contain the true set.
TEST(SmSdp, VerificationMakesALooseSolverAnswerSound) {
  int points = 0;
  for (int k = 0; k < 6; ++k) {
    Rng rng = MakeRng(33, {static_cast<std::uint64_t>(k)});
    const StepCase sc = RandomStep(rng, 4, k % 2 == 0);
    const StepResult loose =
        RunStep(sc, "sm-sdp", {{"tolerance", "1e-3"}, {"max_inflation", "1"}}, true);
    ASSERT_EQ(loose.status, StepStatus::kOk);
    for (const Vec& x : TrueSetPoints(rng, sc, true, 300)) {
      EXPECT_TRUE(loose.set.Contains(x)) << "distance " << loose.set.NormalizedDistance(x);
      ++points;
    }
  }
  EXPECT_GT(points, 100);
}

// A flat prior (rank n - 1, e.g. after an exact measurement) and a zero process half-width: the
// zero columns are dropped from the SDP, and the step stays sound.
TEST(SmSdp, FlatPriorAndZeroHalfWidthsAreSound) {
  int points = 0;
  for (int k = 0; k < 4; ++k) {
    Rng rng = MakeRng(36, {static_cast<std::uint64_t>(k)});
    StepCase sc = RandomStep(rng, 3, true);
    Vec q = sc.model.process_noise.half_widths();
    q(0) = 0.0;
    sc.model.process_noise = NoiseBound::MakeBox(q);
    sc.process_factor = q.asDiagonal();
    const Mat f = RandomGaussian(rng, 3, 2);
    sc.prior = Ellipsoid(sc.prior.center(), f * f.transpose());
    sc.prior_factor = SymmetricSquareRoot(sc.prior.shape());
    const Vec x = sc.prior.center() + sc.prior_factor * UniformInBall(rng, 3);
    sc.truth = sc.model.A * x + sc.model.B * sc.u + q.cwiseProduct(Vec::Constant(3, 1.0));
    sc.y = sc.model.C * sc.truth;
    const StepResult sdp = RunStep(sc, "sm-sdp", {}, true);
    const StepResult ell = RunStep(sc, "sm-ellipsoid", {}, true);
    ASSERT_EQ(sdp.status, StepStatus::kOk);
    EXPECT_LE(sdp.set.Trace(), ell.set.Trace() * (1 + kTraceTol));
    for (const Vec& p : TrueSetPoints(rng, sc, true, 300)) {
      EXPECT_TRUE(sdp.set.Contains(p)) << "distance " << sdp.set.NormalizedDistance(p);
      ++points;
    }
  }
  EXPECT_GT(points, 50);
}

// A point prior and no process noise: the prediction is a point, exact without an SDP.
TEST(SmSdp, PointPredictionIsExact) {
  LinearModel m;
  m.A = Mat::Identity(2, 2);
  m.B = Mat::Zero(2, 0);
  m.C = Mat::Identity(1, 2);
  m.process_noise = NoiseBound::MakeBox(Vec::Zero(2));
  m.observation_noise = NoiseBound::MakeBox(Vec::Constant(1, 1.0));
  m.initial_set = Ellipsoid(Vec::Constant(2, 1.0), Mat::Zero(2, 2));
  auto est = TestRegistry().Create("sm-sdp", m);
  est->Reset(m.initial_set);
  est->Predict(Vec::Zero(0));
  EXPECT_EQ(est->Update(Vec::Constant(1, 1.5)), StepStatus::kDegenerate);  // no direction left
  EXPECT_EQ(est->belief().set.center(), Vec::Constant(2, 1.0));
  EXPECT_EQ(est->belief().set.Trace(), 0.0);
}

// Scalar system x+ = a x + w, y = x+ + v (|w| <= q, |v| <= r), prior [c - e, c + e]: the
// predicted set is the interval a c +- h, h = |a| e + q (a sum of segments is exact in 1-D).
// A measurement interval containing it leaves the optimum P+ = h^2 (c+ = a c); one inside it
// gives P+ = r^2 (c+ = y). Both optima are attained by both forms (gain K = 0 and K = 1).
// SDPA's gap is absolute in the units of the scaled problem, whose unit of P is
// s^2 = (a e)^2 + q^2: the tolerance is 1e-5 s^2.
TEST(SmSdp, ScalarClosedFormOptima) {
  for (const char* shape : {"box", "ellipsoid"}) {
    for (const char* form : {"nullspace", "gain"}) {
      LinearModel m;
      m.A = Mat::Constant(1, 1, -0.8);
      m.B = Mat::Zero(1, 0);
      m.C = Mat::Constant(1, 1, 1.0);
      const double q = 0.3;
      const double e = 1.5;
      const double c = 2.0;
      const double h = 0.8 * e + q;
      const double tol = 1e-5 * (0.64 * e * e + q * q);
      const bool box = std::string(shape) == "box";
      const auto bound = [&](double half_width) {
        return box ? NoiseBound::MakeBox(Vec::Constant(1, half_width))
                   : NoiseBound::MakeEllipsoid(Mat::Constant(1, 1, half_width * half_width));
      };
      m.process_noise = bound(q);
      m.initial_set = Ellipsoid(Vec::Constant(1, c), Mat::Constant(1, 1, e * e));
      // Wide measurement, |y - a c| + h < r: the prediction is the whole true set.
      m.observation_noise = bound(5.0);
      auto est = TestRegistry().Create("sm-sdp", m, {{"form", form}});
      est->Reset(m.initial_set);
      est->Predict(Vec::Zero(0));
      ASSERT_EQ(est->Update(Vec::Constant(1, -0.8 * c + 0.7)), StepStatus::kOk);
      EXPECT_NEAR(est->belief().set.shape()(0, 0), h * h, tol) << shape << " " << form;
      EXPECT_NEAR(est->belief().set.center()(0), -0.8 * c, 1e-4) << shape << " " << form;
      // Narrow measurement well inside the prediction: the measurement interval is the set.
      const double r = 0.2;
      m.observation_noise = bound(r);
      est = TestRegistry().Create("sm-sdp", m, {{"form", form}});
      est->Reset(m.initial_set);
      est->Predict(Vec::Zero(0));
      const double y = -0.8 * c + 0.5;
      ASSERT_EQ(est->Update(Vec::Constant(1, y)), StepStatus::kOk);
      EXPECT_NEAR(est->belief().set.shape()(0, 0), r * r, tol) << shape << " " << form;
      EXPECT_NEAR(est->belief().set.center()(0), y, 1e-4) << shape << " " << form;
    }
  }
}

// Partial overlap in 1-D: the S-procedure with three constraints is not exact there, but the set
// contains the exact interval (its endpoints are the extreme points of the true set).
TEST(SmSdp, ScalarPartialOverlapContainsTheExactInterval) {
  LinearModel m;
  m.A = Mat::Constant(1, 1, 0.9);
  m.B = Mat::Zero(1, 0);
  m.C = Mat::Constant(1, 1, 1.0);
  m.process_noise = NoiseBound::MakeBox(Vec::Constant(1, 0.2));
  m.observation_noise = NoiseBound::MakeBox(Vec::Constant(1, 0.5));
  m.initial_set = Ellipsoid(Vec::Constant(1, 0.0), Mat::Constant(1, 1, 1.0));
  // Prediction [-1.1, 1.1], measurement [0.4, 1.4]: the true set is [0.4, 1.1].
  auto est = TestRegistry().Create("sm-sdp", m);
  est->Reset(m.initial_set);
  est->Predict(Vec::Zero(0));
  ASSERT_EQ(est->Update(Vec::Constant(1, 0.9)), StepStatus::kOk);
  const Ellipsoid& set = est->belief().set;
  EXPECT_TRUE(set.Contains(Vec::Constant(1, 0.4)));
  EXPECT_TRUE(set.Contains(Vec::Constant(1, 1.1)));
  EXPECT_LT(set.Trace(), 1.1 * 1.1);  // better than the prediction
  // The null-space form publishes sm-ellipsoid's exact interval here (it is the smaller set);
  // the gain form keeps the SDP's own answer, which is looser.
  EXPECT_NEAR(set.center()(0), 0.75, 1e-9);
  EXPECT_NEAR(set.Trace(), 0.35 * 0.35, 1e-9);
  auto gain = TestRegistry().Create("sm-sdp", m, {{"form", "gain"}});
  gain->Reset(m.initial_set);
  gain->Predict(Vec::Zero(0));
  ASSERT_EQ(gain->Update(Vec::Constant(1, 0.9)), StepStatus::kOk);
  EXPECT_GT(gain->belief().set.Trace(), set.Trace() * (1 + 1e-3));
}

// A random-stable-like model for the run-level tests.
LinearModel RunModel(bool box) {
  Rng rng = MakeRng(34, {box ? 1u : 0u});
  StepCase sc = RandomStep(rng, 3, box);
  return sc.model;
}

// Fallback through the solver: with an iteration limit of 1 SDPA never converges, so every
// update reports kSolverFailed and publishes the sm-ellipsoid set, and the whole run is
// sm-ellipsoid's, bit for bit.
TEST(SmSdp, SolverFailureFallsBackToSmEllipsoid) {
  for (bool box : {true, false}) {
    const LinearModel m = RunModel(box);
    auto sdp = TestRegistry().Create("sm-sdp-forced", m, {{"max_iterations", "1"}});
    auto ell = TestRegistry().Create("sm-ellipsoid", m);
    sdp->Reset(m.initial_set);
    ell->Reset(m.initial_set);
    Rng rng = MakeRng(35, {});
    for (int t = 0; t < 5; ++t) {
      const Vec y = m.C * ell->belief().set.center() + 0.1 * RandomGaussian(rng, m.obs_dim(), 1);
      EXPECT_EQ(sdp->Update(y), StepStatus::kSolverFailed);
      EXPECT_EQ(ell->Update(y), StepStatus::kOk);
      EXPECT_EQ(sdp->belief().set.center(), ell->belief().set.center());
      EXPECT_EQ(sdp->belief().set.shape(), ell->belief().set.shape());
      const Vec u = RandomGaussian(rng, 1, 1);
      sdp->Predict(u);
      ell->Predict(u);
    }
  }
}

// Fallback through the verification: the re-checked LMI always needs a (round-off sized)
// inflation, so with max_inflation = 0 no solver answer is accepted.
TEST(SmSdp, UnverifiedAnswerFallsBackToSmEllipsoid) {
  const LinearModel m = RunModel(true);
  auto sdp = TestRegistry().Create("sm-sdp-forced", m, {{"max_inflation", "0"}});
  auto ell = TestRegistry().Create("sm-ellipsoid", m);
  for (Estimator* e : {sdp.get(), ell.get()}) {
    e->Reset(m.initial_set);
    e->Predict(Vec::Constant(1, 0.3));
  }
  EXPECT_EQ(sdp->belief().set.shape(), ell->belief().set.shape());  // the prediction is shared
  const Vec y = m.C * ell->belief().set.center();
  EXPECT_EQ(sdp->Update(y), StepStatus::kSolverFailed);
  ell->Update(y);
  EXPECT_EQ(sdp->belief().set.shape(), ell->belief().set.shape());
  EXPECT_EQ(sdp->belief().set.center(), ell->belief().set.center());
}

TEST(SmSdp, InconsistentDataKeepThePredictedSet) {
  const LinearModel m = RunModel(false);
  auto sdp = TestRegistry().Create("sm-sdp", m);
  sdp->Reset(m.initial_set);
  sdp->Predict(Vec::Constant(1, 0.0));
  const Ellipsoid predicted = sdp->belief().set;
  const Vec far = m.C * predicted.center() + Vec::Constant(m.obs_dim(), 1e3);
  EXPECT_EQ(sdp->Update(far), StepStatus::kInconsistent);
  EXPECT_EQ(sdp->belief().set.center(), predicted.center());
  EXPECT_EQ(sdp->belief().set.shape(), predicted.shape());
}

// UpdateMissing keeps the prediction, and the next step predicts from it.
TEST(SmSdp, MissingObservationKeepsThePrediction) {
  const LinearModel m = RunModel(true);
  auto sdp = TestRegistry().Create("sm-sdp", m);
  auto ell = TestRegistry().Create("sm-ellipsoid", m);
  for (Estimator* e : {sdp.get(), ell.get()}) {
    e->Reset(m.initial_set);
    e->Predict(Vec::Constant(1, 0.2));
    EXPECT_EQ(e->UpdateMissing(), StepStatus::kOk);
    e->Predict(Vec::Constant(1, -0.1));
  }
  // Two predictions without an update are two sm-ellipsoid predictions.
  EXPECT_EQ(sdp->belief().set.shape(), ell->belief().set.shape());
  const Vec y = m.C * sdp->belief().set.center();
  EXPECT_EQ(sdp->Update(y), StepStatus::kOk);
}

TEST(SmSdp, IsRegisteredWithItsParameters) {
  const EstimatorInfo& info = TestRegistry().Info("sm-sdp");
  EXPECT_EQ(info.guarantee, Guarantee::kGuaranteed);
  EXPECT_FALSE(info.accepts_nonlinear);
  std::vector<std::string> names;
  for (const ParamSpec& spec : info.params) names.push_back(spec.name);
  EXPECT_EQ(names,
            (std::vector<std::string>{"form", "max_iterations", "tolerance", "max_inflation"}));
  const LinearModel m = RunModel(true);
  EXPECT_FALSE(TestRegistry().Create("sm-sdp", m)->allocation_free());
  EXPECT_THROW(TestRegistry().Create("sm-sdp", m, {{"form", "kalman"}}), InputError);
  EXPECT_THROW(TestRegistry().Create("sm-sdp", m, {{"max_iterations", "0"}}), InputError);
  EXPECT_THROW(TestRegistry().Create("sm-sdp", m, {{"max_iterations", "49"}}), InputError);
  EXPECT_THROW(TestRegistry().Create("sm-sdp", m, {{"tolerance", "1e-12"}}), InputError);
  EXPECT_THROW(TestRegistry().Create("sm-sdp", m, {{"max_inflation", "0"}}), InputError);
  EXPECT_THROW(TestRegistry().Create("sm-sdp", m, {{"tolerance", "1"}}), InputError);
}

}  // namespace
}  // namespace bb

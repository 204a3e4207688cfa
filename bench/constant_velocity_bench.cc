// The 4-state constant-velocity model (x = [px, py, vx, vy], position measured) as a speed
// reference: a plain fixed-size Eigen Kalman filter written the short way (closed-form 2 x 2
// innovation inverse, Sigma -= K S K^T) against the registered estimators on the same trajectory.
//   constant-velocity/reference-kf   the plain filter below
//   constant-velocity/<estimator>    kf, sm-ellipsoid, ukf through the Estimator interface
//   constant-velocity/kf-<variant>   kf with update=standard and/or impl=dynamic
// The reference is checked once against `kf` with the standard update before it is timed: a
// speed reference that computed something else would be no reference.
#include <benchmark/benchmark.h>

#include <Eigen/Dense>
#include <cmath>
#include <memory>
#include <string>

#include "bb/core/random.h"
#include "bb/envs/noise.h"
#include "bb/envs/scenario.h"
#include "bb/envs/simulate.h"
#include "bb/estimators/registry.h"
#include "bb/estimators/step_loop.h"

namespace bb {
namespace {

constexpr int kSteps = 512;

using Vec4 = Eigen::Matrix<double, 4, 1>;
using Mat4 = Eigen::Matrix<double, 4, 4>;
using Vec2 = Eigen::Matrix<double, 2, 1>;
using Mat2 = Eigen::Matrix<double, 2, 2>;
using Mat24 = Eigen::Matrix<double, 2, 4>;
using Mat42 = Eigen::Matrix<double, 4, 2>;

// The moment-matched Kalman filter of `kf` (docs/estimators/kf.md) at n = 4, p = 2, m = 2.
class ReferenceKf {
 public:
  explicit ReferenceKf(const LinearModel& model)
      : a_(model.A),
        b_(model.B),
        c_(model.C),
        q_(model.process_noise.UniformCovariance()),
        r_(model.observation_noise.UniformCovariance()) {}

  void Reset(const Ellipsoid& initial) {
    x_ = initial.center();
    p_ = initial.shape() / 6.0;  // uniform in an ellipsoid in R^4: shape / (n + 2)
  }

  void Update(const Vec2& y) {
    const Mat42 pct = p_ * c_.transpose();
    const Mat2 s = c_ * pct + r_;
    const double det = s(0, 0) * s(1, 1) - s(0, 1) * s(1, 0);
    Mat2 s_inv;
    s_inv << s(1, 1), -s(0, 1), -s(1, 0), s(0, 0);
    s_inv /= det;
    const Mat42 k = pct * s_inv;
    x_ += k * (y - c_ * x_);
    p_ -= k * pct.transpose();
    p_ = 0.5 * (p_ + p_.transpose()).eval();
  }

  void Predict(const Vec2& u) {
    x_ = a_ * x_ + b_ * u;
    p_ = a_ * p_ * a_.transpose() + q_;
  }

  const Vec4& mean() const { return x_; }

 private:
  Mat4 a_;
  Mat42 b_;
  Mat24 c_;
  Mat4 q_;
  Mat2 r_;
  Vec4 x_;
  Mat4 p_;
};

struct CvFixture {
  std::unique_ptr<Scenario> scenario;
  Trajectory trajectory;
};

CvFixture MakeCvFixture() {
  CvFixture f;
  f.scenario = MakeScenario("constant-velocity", {});
  auto noise = MakeNoiseGenerator("uniform", {});
  Rng rng = MakeRng(2024, {StableHash("constant-velocity")});
  f.trajectory = Simulate(*f.scenario, *noise, {.steps = kSteps}, rng);
  return f;
}

// The largest difference between the reference's mean and kf's (standard update) over the
// trajectory; both compute the same filter, so it is round-off.
double ReferenceDeviation(const CvFixture& f) {
  auto kf = BuiltinRegistry().Create("kf", f.scenario->model(), {{"update", "standard"}});
  ReferenceKf reference(f.scenario->model().linear);
  const Ellipsoid& initial = f.scenario->model().initial_set();
  kf->Reset(initial);
  reference.Reset(initial);
  double worst = 0;
  for (int t = 0; t < kSteps; ++t) {
    UpdateAt(*kf, f.trajectory, t);
    reference.Update(f.trajectory.observations.col(t));
    worst = std::fmax(worst, (kf->belief().set.center() - reference.mean()).cwiseAbs().maxCoeff());
    PredictFrom(*kf, f.trajectory, t);
    reference.Predict(f.trajectory.inputs.col(t));
  }
  return worst;
}

void BM_ReferenceKf(benchmark::State& state) {
  const CvFixture f = MakeCvFixture();
  if (const double deviation = ReferenceDeviation(f); !(deviation < 1e-9)) {
    state.SkipWithError("the reference filter does not match kf");
    return;
  }
  ReferenceKf filter(f.scenario->model().linear);
  const Ellipsoid& initial = f.scenario->model().initial_set();
  filter.Reset(initial);
  int t = 0;
  for (auto _ : state) {
    if (t == kSteps) {
      filter.Reset(initial);
      t = 0;
    }
    filter.Update(f.trajectory.observations.col(t));
    filter.Predict(f.trajectory.inputs.col(t));
    benchmark::DoNotOptimize(filter.mean().data());
    ++t;
  }
}

void BM_Estimator(benchmark::State& state, const std::string& name, const RawParams& params) {
  const CvFixture f = MakeCvFixture();
  auto estimator = BuiltinRegistry().Create(name, f.scenario->model(), params);
  const Ellipsoid& initial = f.scenario->model().initial_set();
  estimator->Reset(initial);
  int t = 0;
  for (auto _ : state) {
    if (t == kSteps) {
      estimator->Reset(initial);
      t = 0;
    }
    UpdateAt(*estimator, f.trajectory, t);
    PredictFrom(*estimator, f.trajectory, t);
    benchmark::DoNotOptimize(estimator->belief().set.shape().data());
    ++t;
  }
}

BENCHMARK(BM_ReferenceKf)->Name("constant-velocity/reference-kf");
BENCHMARK_CAPTURE(BM_Estimator, kf, std::string("kf"), RawParams{})->Name("constant-velocity/kf");
// kf's variants: the short-form update (the reference's), and the dynamic-size instance forced.
BENCHMARK_CAPTURE(BM_Estimator, kf_standard, std::string("kf"), RawParams{{"update", "standard"}})
    ->Name("constant-velocity/kf-standard");
BENCHMARK_CAPTURE(BM_Estimator, kf_dynamic, std::string("kf"), RawParams{{"impl", "dynamic"}})
    ->Name("constant-velocity/kf-dynamic");
BENCHMARK_CAPTURE(BM_Estimator, kf_dynamic_standard, std::string("kf"),
                  RawParams{{"impl", "dynamic"}, {"update", "standard"}})
    ->Name("constant-velocity/kf-dynamic-standard");
BENCHMARK_CAPTURE(BM_Estimator, sm_ellipsoid, std::string("sm-ellipsoid"), RawParams{})
    ->Name("constant-velocity/sm-ellipsoid");
BENCHMARK_CAPTURE(BM_Estimator, ukf, std::string("ukf"), RawParams{})
    ->Name("constant-velocity/ukf");

}  // namespace
}  // namespace bb

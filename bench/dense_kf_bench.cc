// kf's dynamic-size instance against a plain dynamic-size Eigen Kalman filter at n = 64 (p = 32,
// m = 1, random-stable with box bounds: the step/kf/box/n:64 model), on the same trajectory:
//   dense/reference-kf/n:64   the filter below, Eigen::MatrixXd throughout, temporaries as written
//   dense/kf/n:64             kf through the Estimator interface (its belief published each call)
// At this size the step is three n x n x n products and a few n x n x p ones, so the ratio shows
// what kf's interface, workspaces and Joseph evaluation cost over the textbook code with the same
// kernels (target in main.cc; docs/benchmarks.md). The reference computes kf's default update, the
// Joseph form evaluated as kf evaluates it (docs/estimators/kf.md), and is checked against kf to
// 1e-9 relative before it is timed: a reference that computed something else would be none.
#include <benchmark/benchmark.h>

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <cstddef>
#include <limits>

#include "step_fixture.h"

namespace bb {
namespace {

using bench::kSteps;

constexpr int kDenseN = 64;

// The moment-matched Kalman filter of `kf` with its default (Joseph) update, at dynamic size.
class DenseReferenceKf {
 public:
  explicit DenseReferenceKf(const LinearModel& model)
      : a_(model.A),
        b_(model.B),
        c_(model.C),
        q_(model.process_noise.UniformCovariance()),
        r_(model.observation_noise.UniformCovariance()) {}

  void Reset(const Ellipsoid& initial) {
    x_ = initial.center();
    // Uniform in an ellipsoid in R^n: shape / (n + 2).
    p_ = initial.shape() / (static_cast<double>(x_.size()) + 2.0);
    p_ = (0.5 * (p_ + p_.transpose())).eval();
  }

  // K = P C^T S^-1 (S = C P C^T + R, by its Cholesky factor), then the Joseph form
  // (I - K C) P (I - K C)^T + K R K^T written as P - K (P C^T)^T - E K^T with E = P C^T - K S.
  // False, keeping the prediction, when S is not positive definite.
  bool Update(const Eigen::VectorXd& y) {
    const Eigen::MatrixXd pxy = p_ * c_.transpose();
    const Eigen::MatrixXd s = c_ * pxy + r_;
    const Eigen::LLT<Eigen::MatrixXd> llt(s);
    if (llt.info() != Eigen::Success) return false;
    const Eigen::MatrixXd k = llt.solve(pxy.transpose()).transpose();
    x_ += k * (y - c_ * x_);
    const Eigen::MatrixXd e = pxy - k * s;
    p_ -= k * pxy.transpose();
    p_ -= e * k.transpose();
    p_ = (0.5 * (p_ + p_.transpose())).eval();
    return true;
  }

  void Predict(const Eigen::VectorXd& u) {
    x_ = a_ * x_ + b_ * u;
    p_ = a_ * p_ * a_.transpose() + q_;
    p_ = (0.5 * (p_ + p_.transpose())).eval();
  }

  const Eigen::VectorXd& mean() const { return x_; }
  const Eigen::MatrixXd& covariance() const { return p_; }

 private:
  Eigen::MatrixXd a_;
  Eigen::MatrixXd b_;
  Eigen::MatrixXd c_;
  Eigen::MatrixXd q_;
  Eigen::MatrixXd r_;
  Eigen::VectorXd x_;
  Eigen::MatrixXd p_;
};

bench::StepFixture MakeDenseFixture() {
  return bench::MakeFixture("random-stable", bench::RandomStable(kDenseN, "box"), "kf", {});
}

// The largest difference between the reference's mean and covariance and kf's over the whole
// trajectory, each relative to the largest entry of the reference's (max norm); both compute the
// same filter, so it is round-off.
double ReferenceDeviation(bench::StepFixture& f) {
  Estimator& kf = *f.estimator;
  DenseReferenceKf reference(f.scenario->model().linear);
  const Ellipsoid& initial = f.scenario->model().initial_set();
  kf.Reset(initial);
  reference.Reset(initial);
  double worst = 0;
  // A NaN deviation is kept (it fails the check), which std::max would drop.
  const auto keep_worst = [&](double deviation) {
    if (!(deviation <= worst)) worst = deviation;
  };
  const auto compare = [&] {
    const Belief& b = kf.belief();
    keep_worst((b.mean - reference.mean()).cwiseAbs().maxCoeff() /
               reference.mean().cwiseAbs().maxCoeff());
    keep_worst((b.covariance - reference.covariance()).cwiseAbs().maxCoeff() /
               reference.covariance().cwiseAbs().maxCoeff());
  };
  for (int t = 0; t < kSteps; ++t) {
    if (f.trajectory.observed[static_cast<std::size_t>(t)]) {
      if (UpdateAt(kf, f.trajectory, t) != StepStatus::kOk ||
          !reference.Update(f.trajectory.observations.col(t))) {
        return std::numeric_limits<double>::infinity();
      }
    }
    compare();
    PredictFrom(kf, f.trajectory, t);
    reference.Predict(f.trajectory.inputs.col(t));
    compare();
  }
  return worst;
}

void BM_DenseReferenceKf(benchmark::State& state) {
  bench::StepFixture f = MakeDenseFixture();
  if (const double deviation = ReferenceDeviation(f); !(deviation < 1e-9)) {
    state.SkipWithError("the reference filter does not match kf");
    return;
  }
  DenseReferenceKf filter(f.scenario->model().linear);
  const Ellipsoid& initial = f.scenario->model().initial_set();
  filter.Reset(initial);
  int t = 0;
  for (auto _ : state) {
    if (t == kSteps) {
      filter.Reset(initial);
      t = 0;
    }
    if (f.trajectory.observed[static_cast<std::size_t>(t)]) {
      filter.Update(f.trajectory.observations.col(t));
    }
    filter.Predict(f.trajectory.inputs.col(t));
    benchmark::DoNotOptimize(filter.covariance().data());
    ++t;
  }
  state.SetLabel("p=32");
}

void BM_DenseKf(benchmark::State& state) {
  bench::StepFixture f = MakeDenseFixture();
  bench::RunSteps(state, f);
  state.SetLabel("p=32");
}

BENCHMARK(BM_DenseReferenceKf)->Name("dense/reference-kf/n:64");
BENCHMARK(BM_DenseKf)->Name("dense/kf/n:64");

}  // namespace
}  // namespace bb

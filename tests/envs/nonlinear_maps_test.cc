// The smooth maps of the nonlinear scenarios (pendulum, van-der-pol) and the linearisation
// remainder they feed: Jacobians against central finite differences, Hessian bounds never below
// the Hessian anywhere in the box, remainder half-widths never below the actual remainder, and the
// remainder exact on a quadratic map whose Hessian has a consistent sign pattern.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include "bb/core/params.h"
#include "bb/core/random.h"
#include "bb/core/smooth_map.h"
#include "bb/envs/scenario.h"

namespace bb {
namespace {

// Central differences with step h have truncation error h^2 |g'''| / 6 and rounding error
// ~eps |g| / h; with h = 1e-5 (1 + |x|) and |g|, |g'''| <= ~100 on these maps both are below 1e-8.
// 1e-6 relative to max(1, |J|) leaves room without hiding a wrong entry (errors are O(dt) at
// least).
constexpr double kJacobianStep = 1e-5;
constexpr double kJacobianTol = 1e-6;
// Second differences with step h: truncation h^2 |g''''| / 12 and rounding ~4 eps |g| / h^2; with
// h = 1e-4 (1 + |x|) both stay below ~1e-7 here, so 1e-6 (1 + bound) absorbs them; a bound that
// misses a real peak (an endpoint-only sine, a forgotten cross term) is off by far more.
constexpr double kHessianStep = 1e-4;
constexpr double kHessianTol = 1e-6;
// The remainder g(x) - g(c) - J (x - c) is computed with a rounding error of a few ulps of
// |g(x)| + |g(c)| + |J| |x - c|: 1e-12 of that is far above it.
constexpr double kRemainderRoundoff = 1e-12;
constexpr int kRandomBoxes = 300;
constexpr int kPointsPerBox = 40;

struct MapCase {
  std::string name;
  std::shared_ptr<const SmoothMap> map;
  double center_range;  // centres uniform in [-r, r]^n
  double delta_max;     // half-widths uniform in [0, d]
};

std::vector<MapCase> MapCases() {
  std::vector<MapCase> cases;
  // Non-default parameters so that no entry is accidentally 1 or 0.
  const auto pendulum = MakeScenario(
      "pendulum", {{"dt", "0.07"}, {"gravity_over_length", "7.3"}, {"damping", "0.9"}});
  cases.push_back({"pendulum_dynamics", pendulum->model().dynamics, 8.0, 2.0});
  const auto horizontal =
      MakeScenario("pendulum", {{"measurement", "horizontal"}, {"length", "1.7"}});
  cases.push_back({"pendulum_horizontal", horizontal->model().observation, 8.0, 2.0});
  const auto position = MakeScenario("pendulum", {{"measurement", "position"}, {"length", "0.6"}});
  cases.push_back({"pendulum_position", position->model().observation, 8.0, 2.0});
  const auto vdp = MakeScenario("van-der-pol", {{"mu", "1.6"}, {"dt", "0.04"}});
  cases.push_back({"van_der_pol_dynamics", vdp->model().dynamics, 3.0, 1.5});
  return cases;
}

Vec RandomVec(Rng& rng, int n, double lo, double hi) {
  Vec v(n);
  for (int i = 0; i < n; ++i) v(i) = Uniform(rng, lo, hi);
  return v;
}

Vec Eval(const SmoothMap& g, const Vec& x, const Vec& u) {
  Vec out(g.out_dim());
  g.Evaluate(x, u, out);
  return out;
}

// d^2 g_i / dx_j dx_k at x by central second differences (all outputs at once: (k n) x n).
Mat FiniteDifferenceHessian(const SmoothMap& g, const Vec& x, const Vec& u) {
  const int n = g.state_dim();
  Mat h(g.out_dim() * n, n);
  for (int j = 0; j < n; ++j) {
    for (int k = 0; k < n; ++k) {
      const double sj = kHessianStep * (1 + std::abs(x(j)));
      const double sk = kHessianStep * (1 + std::abs(x(k)));
      Vec pp = x, pm = x, mp = x, mm = x;
      pp(j) += sj, pp(k) += sk;
      pm(j) += sj, pm(k) -= sk;
      mp(j) -= sj, mp(k) += sk;
      mm(j) -= sj, mm(k) -= sk;
      const Vec d =
          (Eval(g, pp, u) - Eval(g, pm, u) - Eval(g, mp, u) + Eval(g, mm, u)) / (4 * sj * sk);
      for (int i = 0; i < g.out_dim(); ++i) h(i * n + j, k) = d(i);
    }
  }
  return h;
}

class SmoothMapTest : public ::testing::TestWithParam<int> {
 protected:
  static const MapCase& Case() {
    static const std::vector<MapCase> cases = MapCases();
    return cases[static_cast<std::size_t>(GetParam())];
  }
};

TEST_P(SmoothMapTest, JacobianMatchesCentralDifferences) {
  const MapCase& c = Case();
  const SmoothMap& g = *c.map;
  const int n = g.state_dim();
  Rng rng = MakeRng(11, {StableHash(c.name)});
  Mat jac(g.out_dim(), n);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec x = RandomVec(rng, n, -c.center_range, c.center_range);
    const Vec u = RandomVec(rng, g.input_dim(), -3, 3);
    g.Jacobian(x, u, jac);
    for (int j = 0; j < n; ++j) {
      const double s = kJacobianStep * (1 + std::abs(x(j)));
      Vec xp = x, xm = x;
      xp(j) += s;
      xm(j) -= s;
      const Vec column = (Eval(g, xp, u) - Eval(g, xm, u)) / (2 * s);
      for (int i = 0; i < g.out_dim(); ++i) {
        EXPECT_NEAR(jac(i, j), column(i), kJacobianTol * std::max(1.0, std::abs(jac(i, j))))
            << c.name << " entry (" << i << ", " << j << ") at x = " << x.transpose();
      }
    }
  }
}

// Soundness of HessianBound: the Hessian at random points of random boxes (and at the corners)
// never exceeds the bound, entrywise.
TEST_P(SmoothMapTest, HessianBoundHoldsEverywhereInTheBox) {
  const MapCase& c = Case();
  const SmoothMap& g = *c.map;
  const int n = g.state_dim();
  Rng rng = MakeRng(12, {StableHash(c.name)});
  Mat bound(g.out_dim() * n, n);
  double closest = -1;  // the largest fraction of the bound reached: the bound is not vacuous
  for (int box = 0; box < kRandomBoxes; ++box) {
    const Vec center = RandomVec(rng, n, -c.center_range, c.center_range);
    const Vec delta = RandomVec(rng, n, 0, c.delta_max);
    const Vec u = RandomVec(rng, g.input_dim(), -3, 3);
    g.HessianBound(center, delta, u, bound);
    ASSERT_TRUE(bound.allFinite()) << c.name;
    ASSERT_GE(bound.minCoeff(), 0) << c.name;
    for (int k = 0; k < kPointsPerBox + (1 << n); ++k) {
      Vec x(n);
      for (int j = 0; j < n; ++j) {
        // The first 2^n points are the corners, then uniform points.
        x(j) = k < (1 << n) ? center(j) + ((k >> j) & 1 ? 1 : -1) * delta(j)
                            : center(j) + Uniform(rng, -1, 1) * delta(j);
      }
      const Mat h = FiniteDifferenceHessian(g, x, u);
      for (int r = 0; r < h.rows(); ++r) {
        for (int s = 0; s < n; ++s) {
          EXPECT_LE(std::abs(h(r, s)), bound(r, s) + kHessianTol * (1 + bound(r, s)))
              << c.name << " entry (" << r << ", " << s << ") at x = " << x.transpose()
              << ", box centre " << center.transpose() << ", delta " << delta.transpose();
          if (bound(r, s) > 1e-3) closest = std::max(closest, std::abs(h(r, s)) / bound(r, s));
        }
      }
    }
  }
  EXPECT_GT(closest, 0.9) << c.name << ": the bound is never approached";
}

// LinearizationRemainder: at random points and corners of random boxes,
// |g(x) - g(c) - J(c) (x - c)|_i <= out_i.
TEST_P(SmoothMapTest, RemainderBoundHoldsEverywhereInTheBox) {
  const MapCase& c = Case();
  const SmoothMap& g = *c.map;
  const int n = g.state_dim();
  const int k = g.out_dim();
  Rng rng = MakeRng(13, {StableHash(c.name)});
  Mat workspace(k * n, n);
  Vec out(k);
  Mat jac(k, n);
  double closest = 0;
  for (int box = 0; box < kRandomBoxes; ++box) {
    const Vec center = RandomVec(rng, n, -c.center_range, c.center_range);
    const Vec delta = RandomVec(rng, n, 0, c.delta_max);
    const Vec u = RandomVec(rng, g.input_dim(), -3, 3);
    LinearizationRemainder(g, center, delta, u, workspace, out);
    g.Jacobian(center, u, jac);
    const Vec gc = Eval(g, center, u);
    for (int p = 0; p < kPointsPerBox + (1 << n); ++p) {
      Vec x(n);
      for (int j = 0; j < n; ++j) {
        x(j) = p < (1 << n) ? center(j) + ((p >> j) & 1 ? 1 : -1) * delta(j)
                            : center(j) + Uniform(rng, -1, 1) * delta(j);
      }
      const Vec gx = Eval(g, x, u);
      const Vec linear = jac * (x - center);
      for (int i = 0; i < k; ++i) {
        const double actual = std::abs(gx(i) - gc(i) - linear(i));
        const double roundoff =
            kRemainderRoundoff * (std::abs(gx(i)) + std::abs(gc(i)) + std::abs(linear(i)));
        EXPECT_LE(actual, out(i) + roundoff)
            << c.name << " output " << i << " at x = " << x.transpose() << ", centre "
            << center.transpose() << ", delta " << delta.transpose();
        if (out(i) > 1e-6) closest = std::max(closest, actual / out(i));
      }
    }
  }
  // Taylor with a sup of the Hessian over the box is tight to first order: some corner comes
  // close to the bound.
  EXPECT_GT(closest, 0.5) << c.name;
}

INSTANTIATE_TEST_SUITE_P(Scenarios, SmoothMapTest, ::testing::Range(0, 4),
                         [](const ::testing::TestParamInfo<int>& param_info) {
                           return MapCases()[static_cast<std::size_t>(param_info.param)].name;
                         });

// A sine whose peak lies inside the box but not at its ends: an enclosure that only looked at the
// end points (sin(pi/2 +- 0.3) = cos 0.3 ~ 0.955) would be too small.
TEST(PendulumHessianBound, CoversAPeakInsideTheInterval) {
  const double dt = 0.05, g_over_l = 9.81;
  const auto pendulum = MakeScenario("pendulum", {});
  const SmoothMap& f = *pendulum->model().dynamics;
  Mat bound(4, 2);
  Vec center(2), delta(2);
  center << std::numbers::pi / 2, 0.0;
  delta << 0.3, 1.0;
  f.HessianBound(center, delta, Vec::Zero(1), bound);
  // Slack of the interval enclosure: 64 ulps per unit of 1 + |angle| (kTrigSlack in
  // scenario_pendulum.cc), times dt g/l: below 1e-13.
  EXPECT_NEAR(bound(2, 0), dt * g_over_l, 1e-13);
  // And away from the peak it follows |sin| at the nearer end: [0.1, 0.5] gives sin(0.5).
  center << 0.3, 0.0;
  delta << 0.2, 1.0;
  f.HessianBound(center, delta, Vec::Zero(1), bound);
  EXPECT_NEAR(bound(2, 0), dt * g_over_l * std::sin(0.5), 1e-13);
  EXPECT_EQ(bound(0, 0), 0);  // the angle row is linear
  EXPECT_EQ(bound(3, 1), 0);  // so is the rate's dependence on the rate
}

// g_i(x, u) = 1/2 x^T A_i x + b_i^T x + u_0 with a constant Hessian A_i: its remainder over any
// box is exactly 1/2 (x - c)^T A_i (x - c), so the bound 1/2 delta^T |A_i| delta is attained at the
// corner c + s o delta when A_i = D_s M D_s with M >= 0 entrywise (s a sign vector).
class QuadraticMap final : public SmoothMap {
 public:
  QuadraticMap(std::vector<Mat> hessians, Mat linear)
      : SmoothMap(static_cast<int>(linear.cols()), 1, static_cast<int>(linear.rows())),
        hessians_(std::move(hessians)),
        linear_(std::move(linear)) {}
  void Evaluate(const VecRef& x, const VecRef& u, Eigen::Ref<Vec> out) const override {
    for (int i = 0; i < out_dim(); ++i) {
      out(i) = 0.5 * x.dot(hessians_[i] * x) + linear_.row(i).dot(x) + u(0);
    }
  }
  void Jacobian(const VecRef& x, const VecRef& /*u*/, Eigen::Ref<Mat> jac) const override {
    for (int i = 0; i < out_dim(); ++i)
      jac.row(i) = (hessians_[i] * x).transpose() + linear_.row(i);
  }
  void HessianBound(const VecRef& /*center*/, const VecRef& /*delta*/, const VecRef& /*u*/,
                    Eigen::Ref<Mat> bound) const override {
    const int n = state_dim();
    for (int i = 0; i < out_dim(); ++i) bound.middleRows(i * n, n) = hessians_[i].cwiseAbs();
  }

 private:
  std::vector<Mat> hessians_;
  Mat linear_;
};

TEST(LinearizationRemainder, IsExactOnAQuadraticMapAtTheSignCorner) {
  // The remainder 1/2 s^T A s at the corner is a sum of n^2 products: 1e-12 relative is far
  // above its rounding and far below any real gap.
  constexpr double kTightTol = 1e-12;
  constexpr int n = 4;
  constexpr int k = 3;
  Rng rng = MakeRng(14, {});
  for (int trial = 0; trial < 100; ++trial) {
    std::vector<Mat> hessians;
    std::vector<Vec> signs;
    for (int i = 0; i < k; ++i) {
      Mat m(n, n);
      for (int a = 0; a < n; ++a) {
        for (int b = 0; b <= a; ++b) m(a, b) = m(b, a) = Uniform(rng, 0, 2);
      }
      Vec s(n);
      for (int a = 0; a < n; ++a) s(a) = Uniform(rng, 0, 1) < 0.5 ? -1.0 : 1.0;
      hessians.push_back(s.asDiagonal() * m * s.asDiagonal());
      signs.push_back(s);
    }
    Mat linear(k, n);
    for (int i = 0; i < k; ++i) linear.row(i) = RandomVec(rng, n, -1, 1).transpose();
    const QuadraticMap g(hessians, linear);
    const Vec center = RandomVec(rng, n, -2, 2);
    const Vec delta = RandomVec(rng, n, 0.01, 1.5);
    const Vec u = RandomVec(rng, 1, -1, 1);
    Mat workspace(k * n, n);
    Vec out(k);
    LinearizationRemainder(g, center, delta, u, workspace, out);
    Mat jac(k, n);
    g.Jacobian(center, u, jac);
    const Vec gc = Eval(g, center, u);
    for (int i = 0; i < k; ++i) {
      const Vec corner = center + signs[static_cast<std::size_t>(i)].cwiseProduct(delta);
      const Vec e = corner - center;
      const double actual = std::abs(Eval(g, corner, u)(i) - gc(i) - (jac * e)(i));
      EXPECT_NEAR(actual, out(i), kTightTol * (1 + out(i))) << "trial " << trial << " output " << i;
      // Inside the box it is never exceeded.
      for (int p = 0; p < 20; ++p) {
        Vec x = center;
        for (int a = 0; a < n; ++a) x(a) += Uniform(rng, -1, 1) * delta(a);
        const double inner = std::abs(Eval(g, x, u)(i) - gc(i) - (jac * (x - center))(i));
        EXPECT_LE(inner, out(i) * (1 + kTightTol) + kTightTol);
      }
    }
  }
}

}  // namespace
}  // namespace bb

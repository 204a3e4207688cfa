// The deterministic generators: sinusoid and bias. They draw nothing from the rng.
#include <cmath>
#include <numbers>

#include "noise_generators.h"
#include "sampling.h"

namespace bb::envs_internal {
namespace {

// Whitened component i at step t is s_i = sin(2 pi t / period_i + phase_i) with
// period_i = period + i period_step and phase_i = phase + i phase_step, so |s|_inf <= 1.
// Box: w_i = q_i s_i. Ellipsoid: s is mapped radially from the cube to the ball,
// s |s|_inf / |s|_2, which keeps the gauge |s|_inf; so in both cases the noise touches the bound
// whenever one component peaks.
class SinusoidGenerator final : public NoiseGenerator {
 public:
  SinusoidGenerator(double period, double period_step, double phase, double phase_step)
      : period_(period), period_step_(period_step), phase_(phase), phase_step_(phase_step) {}

 private:
  void DoSample(const NoiseBound& bound, int t, Rng& /*rng*/, Eigen::Ref<Vec> out) const override {
    const int r = WhitenedDim(bound);
    if (r == 0) {
      out.setZero();
      return;
    }
    Vec& s = WhitenedScratch(r);
    for (int i = 0; i < r; ++i) {
      const double period = period_ + i * period_step_;
      const double phase = phase_ + i * phase_step_;
      s(i) = std::sin(2 * std::numbers::pi * t / period + phase);
    }
    if (!bound.is_box()) {
      const double norm2 = s.norm();
      if (norm2 > 0) s *= s.cwiseAbs().maxCoeff() / norm2;
    }
    FromWhitenedInto(bound, s, out);
  }

  double period_;
  double period_step_;
  double phase_;
  double phase_step_;
};

// A constant offset fraction * a, a = AnchorPoint (the +q corner of a box; for an ellipsoid the
// support point in direction (1, ..., 1)): the worst case for an estimator that assumes zero-mean
// noise.
class BiasGenerator final : public NoiseGenerator {
 public:
  explicit BiasGenerator(double fraction) : fraction_(fraction) {}
  bool initial_on_boundary() const override { return true; }

 private:
  void DoSample(const NoiseBound& bound, int /*t*/, Rng& /*rng*/,
                Eigen::Ref<Vec> out) const override {
    out = fraction_ * ScratchAnchorPoint(bound);
  }

  double fraction_;
};

}  // namespace

NoiseGeneratorDef SinusoidNoise() {
  return {{"sinusoid",
           "deterministic: whitened component i is sin(2 pi t / (period + i period_step) + phase + "
           "i phase_step), amplitude at the bound",
           {ParamSpec::Double("period", 20, 1e-3, 1e9, "period of component 0, in steps"),
            ParamSpec::Double("period_step", 0, 0, 1e9, "period increment per component, in steps"),
            ParamSpec::Double("phase", 0, -1e3, 1e3, "phase of component 0, in radians"),
            ParamSpec::Double("phase_step", std::numbers::pi / 2, -1e3, 1e3,
                              "phase increment per component, in radians")}},
          [](const ParamValues& params) -> std::unique_ptr<NoiseGenerator> {
            return std::make_unique<SinusoidGenerator>(
                params.GetDouble("period"), params.GetDouble("period_step"),
                params.GetDouble("phase"), params.GetDouble("phase_step"));
          }};
}

NoiseGeneratorDef BiasNoise() {
  return {{"bias",
           "constant offset fraction * a, a = the +q corner of a box or the ellipsoid's support "
           "point in direction 1; x_0 on the boundary of the initial set",
           {ParamSpec::Double("fraction", 1.0, -1.0, 1.0,
                              "offset as a fraction of the anchor point (1 = on the bound)")}},
          [](const ParamValues& params) -> std::unique_ptr<NoiseGenerator> {
            return std::make_unique<BiasGenerator>(params.GetDouble("fraction"));
          }};
}

}  // namespace bb::envs_internal

// The random generators that are simple maps of uniform draws: uniform, boundary, vertex, bimodal.
#include <cmath>

#include "noise_generators.h"
#include "sampling.h"

namespace bb::envs_internal {
namespace {

// A random sign, +1 or -1 with probability 1/2 each.
double RandomSign(Rng& rng) { return Uniform(rng, 0.0, 1.0) < 0.5 ? -1.0 : 1.0; }

// Uniform in the bound: independent uniform components for a box, the unit ball mapped through
// the semi-axes for an ellipsoid.
void UniformSample(const NoiseBound& bound, Rng& rng, Eigen::Ref<Vec> out) {
  if (bound.is_box()) {
    for (int i = 0; i < bound.dim(); ++i) {
      const double q = bound.half_widths()(i);
      out(i) = Uniform(rng, -q, q);
    }
    return;
  }
  const int r = WhitenedDim(bound);
  if (r == 0) {
    out.setZero();
    return;
  }
  FromWhitenedInto(bound, ScratchUniformInBall(rng, r), out);
}

class UniformGenerator final : public NoiseGenerator {
 private:
  void DoSample(const NoiseBound& bound, int /*t*/, Rng& rng, Eigen::Ref<Vec> out) const override {
    UniformSample(bound, rng, out);
  }
};

// Box: a face chosen uniformly among the axes with a nonzero half-width, a random side, the
// other components uniform (so |w|_inf / q = 1 exactly). Ellipsoid: the unit sphere mapped
// through the semi-axes (gauge 1 exactly, up to round-off).
class BoundaryGenerator final : public NoiseGenerator {
 public:
  bool initial_on_boundary() const override { return true; }

 private:
  void DoSample(const NoiseBound& bound, int /*t*/, Rng& rng, Eigen::Ref<Vec> out) const override {
    if (!bound.is_box()) {
      const int r = WhitenedDim(bound);
      if (r == 0) {
        out.setZero();
        return;
      }
      FromWhitenedInto(bound, ScratchUniformOnSphere(rng, r), out);
      return;
    }
    UniformSample(bound, rng, out);
    int active = 0;
    for (int i = 0; i < bound.dim(); ++i) active += bound.half_widths()(i) > 0 ? 1 : 0;
    if (active == 0) return;
    int pick = static_cast<int>(Uniform(rng, 0.0, active));
    if (pick >= active) pick = active - 1;  // guards the (impossible in exact arithmetic) edge
    for (int i = 0; i < bound.dim(); ++i) {
      if (!(bound.half_widths()(i) > 0)) continue;
      if (pick-- == 0) {
        out(i) = RandomSign(rng) * bound.half_widths()(i);
        break;
      }
    }
  }
};

// Box: a corner with independent random signs. Ellipsoid: an end of a principal semi-axis chosen
// uniformly (the ellipsoid's "vertices").
class VertexGenerator final : public NoiseGenerator {
 public:
  bool initial_on_boundary() const override { return true; }

 private:
  void DoSample(const NoiseBound& bound, int /*t*/, Rng& rng, Eigen::Ref<Vec> out) const override {
    if (bound.is_box()) {
      for (int i = 0; i < bound.dim(); ++i) out(i) = RandomSign(rng) * bound.half_widths()(i);
      return;
    }
    const auto axes = PrincipalAxes(bound.ellipsoid_shape());
    const int r = static_cast<int>(axes->cols());
    if (r == 0) {
      out.setZero();
      return;
    }
    int pick = static_cast<int>(Uniform(rng, 0.0, r));
    if (pick >= r) pick = r - 1;
    out = RandomSign(rng) * axes->col(pick);
  }
};

// w = s (1 - spread) a + spread u with s a random sign, a the anchor point (AnchorPoint: the +q
// corner of a box, the support point in direction (1, ..., 1) of an ellipsoid) and u uniform in
// the bound: two clusters of mass near +a and -a. Inside by convexity.
class BimodalGenerator final : public NoiseGenerator {
 public:
  explicit BimodalGenerator(double spread) : spread_(spread) {}

 private:
  void DoSample(const NoiseBound& bound, int /*t*/, Rng& rng, Eigen::Ref<Vec> out) const override {
    const double sign = RandomSign(rng);
    UniformSample(bound, rng, out);  // u
    out = sign * (1 - spread_) * ScratchAnchorPoint(bound) + spread_ * out;
  }

  double spread_;
};

}  // namespace

NoiseGeneratorDef UniformNoise() {
  return {{"uniform",
           "uniform in the bound (box: independent components; ellipsoid: uniform in it)",
           {}},
          [](const ParamValues&) -> std::unique_ptr<NoiseGenerator> {
            return std::make_unique<UniformGenerator>();
          }};
}

NoiseGeneratorDef BoundaryNoise() {
  return {{"boundary",
           "uniform on the boundary (box: a random face; ellipsoid: the sphere through its "
           "semi-axes); x_0 on the boundary of the initial set",
           {}},
          [](const ParamValues&) -> std::unique_ptr<NoiseGenerator> {
            return std::make_unique<BoundaryGenerator>();
          }};
}

NoiseGeneratorDef VertexNoise() {
  return {{"vertex",
           "box corners with random signs; ellipsoid: ends of a random principal semi-axis; x_0 "
           "on the boundary of the initial set",
           {}},
          [](const ParamValues&) -> std::unique_ptr<NoiseGenerator> {
            return std::make_unique<VertexGenerator>();
          }};
}

NoiseGeneratorDef BimodalNoise() {
  return {{"bimodal",
           "mass near two opposite boundary points +-a (a = the +q corner, or the ellipsoid's "
           "support point in direction 1): s (1 - spread) a + spread u, u uniform",
           {ParamSpec::Double("spread", 0.1, 0.0, 1.0,
                              "weight of the uniform part; 0 puts all mass on +-a")}},
          [](const ParamValues& params) -> std::unique_ptr<NoiseGenerator> {
            return std::make_unique<BimodalGenerator>(params.GetDouble("spread"));
          }};
}

}  // namespace bb::envs_internal

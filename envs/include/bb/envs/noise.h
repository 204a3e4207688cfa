// Noise generators: ways of choosing noise inside a declared bound. Every generator's samples lie
// inside the bound (within kContainmentTol); they differ in how hard they push a filter.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "bb/core/linalg.h"
#include "bb/core/noise_bound.h"
#include "bb/core/params.h"
#include "bb/core/random.h"

namespace bb {

// Generators are stateless after construction (all randomness comes from the rng passed in), so
// one instance may be shared by several threads.
class NoiseGenerator {
 public:
  virtual ~NoiseGenerator() = default;
  // A sample inside `bound` for step t. Deterministic given the rng state.
  Vec Sample(const NoiseBound& bound, int t, Rng& rng) const;
  // The same sample (the same draws, the same values) written into `out`, which has bound.dim()
  // entries (std::invalid_argument otherwise). The built-ins allocate nothing here for box bounds,
  // nor for ellipsoidal ones after a thread's first sample of each rank and dimension (they keep
  // per-thread vectors for the whitened coordinates): the per-step form, for the simulators.
  void SampleInto(const NoiseBound& bound, int t, Rng& rng, Eigen::Ref<Vec> out) const {
    if (out.size() != bound.dim()) ThrowSizeMismatch(out.size(), bound.dim());
    DoSample(bound, t, rng, out);
  }
  // Whether the initial state should be drawn on the boundary of the initial set (the worst-case
  // generators) rather than uniformly inside it.
  virtual bool initial_on_boundary() const { return false; }

 private:
  // The sample into `out` (bound.dim() entries).
  virtual void DoSample(const NoiseBound& bound, int t, Rng& rng, Eigen::Ref<Vec> out) const = 0;
  [[noreturn]] static void ThrowSizeMismatch(Eigen::Index size, int dim);
};

struct NoiseGeneratorInfo {
  std::string name;
  std::string description;
  std::vector<ParamSpec> params;
};

// uniform, boundary, vertex, truncated-gaussian, bimodal, sinusoid, bias.
const std::vector<NoiseGeneratorInfo>& NoiseGenerators();
// Throws InputError(where, ...) for an unknown name (listing the valid ones) or a bad parameter.
std::unique_ptr<NoiseGenerator> MakeNoiseGenerator(const std::string& name, const RawParams& raw,
                                                   const std::string& where = "noise");

// The covariance of the `truncated-gaussian` generator with parameter sigma on `bound`: for a box
// diag(q_i^2) s2(1), for an ellipsoid of rank r with shape Q, Q s2(r), where
// s2(r) = sigma^2 F_{r+2}(1 / sigma^2) / F_r(1 / sigma^2) and F_k is the chi2_k distribution
// function. It is below the covariance of the uniform distribution on the bound for every sigma and
// tends to it as sigma grows. Throws std::invalid_argument unless sigma > 0 is finite.
Mat TruncatedGaussianCovariance(const NoiseBound& bound, double sigma);

}  // namespace bb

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

class NoiseGenerator {
 public:
  virtual ~NoiseGenerator() = default;
  // A sample inside `bound` for step t. Deterministic given the rng state.
  virtual Vec Sample(const NoiseBound& bound, int t, Rng& rng) const = 0;
  // Whether the initial state should be drawn on the boundary of the initial set (the worst-case
  // generators) rather than uniformly inside it.
  virtual bool initial_on_boundary() const { return false; }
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

}  // namespace bb

// The built-in noise generators (private to envs; the public entry points are in noise.h).
#pragma once

#include <memory>

#include "bb/core/params.h"
#include "bb/envs/noise.h"

namespace bb::envs_internal {

struct NoiseGeneratorDef {
  NoiseGeneratorInfo info;
  std::unique_ptr<NoiseGenerator> (*make)(const ParamValues& params);
};

// noise_random.cc
NoiseGeneratorDef UniformNoise();
NoiseGeneratorDef BoundaryNoise();
NoiseGeneratorDef VertexNoise();
NoiseGeneratorDef BimodalNoise();
// noise_truncated_gaussian.cc
NoiseGeneratorDef TruncatedGaussianNoise();
// noise_deterministic.cc
NoiseGeneratorDef SinusoidNoise();
NoiseGeneratorDef BiasNoise();

}  // namespace bb::envs_internal

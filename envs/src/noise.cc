#include "bb/envs/noise.h"

#include <fmt/format.h>

#include <stdexcept>

#include "bb/core/error.h"
#include "catalog.h"
#include "noise_generators.h"

namespace bb {
namespace {

const std::vector<envs_internal::NoiseGeneratorDef>& Definitions() {
  static const std::vector<envs_internal::NoiseGeneratorDef> defs = {
      envs_internal::UniformNoise(), envs_internal::BoundaryNoise(),
      envs_internal::VertexNoise(),  envs_internal::TruncatedGaussianNoise(),
      envs_internal::BimodalNoise(), envs_internal::SinusoidNoise(),
      envs_internal::BiasNoise(),
  };
  return defs;
}

}  // namespace

const std::vector<NoiseGeneratorInfo>& NoiseGenerators() {
  static const std::vector<NoiseGeneratorInfo> infos =
      envs_internal::InfosOf<NoiseGeneratorInfo>(Definitions());
  return infos;
}

Vec NoiseGenerator::Sample(const NoiseBound& bound, int t, Rng& rng) const {
  Vec out(bound.dim());
  DoSample(bound, t, rng, out);
  return out;
}

void NoiseGenerator::ThrowSizeMismatch(Eigen::Index size, int dim) {
  throw std::invalid_argument(
      fmt::format("NoiseGenerator::SampleInto: {} entries for a bound of {}", size, dim));
}

std::unique_ptr<NoiseGenerator> MakeNoiseGenerator(const std::string& name, const RawParams& raw,
                                                   const std::string& where) {
  return envs_internal::MakeFromCatalog(Definitions(), "noise generator", name, raw, where);
}

}  // namespace bb

#include "bb/envs/noise.h"

#include <fmt/format.h>

#include "bb/core/error.h"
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
  static const std::vector<NoiseGeneratorInfo> infos = [] {
    std::vector<NoiseGeneratorInfo> out;
    for (const auto& def : Definitions()) out.push_back(def.info);
    return out;
  }();
  return infos;
}

std::unique_ptr<NoiseGenerator> MakeNoiseGenerator(const std::string& name, const RawParams& raw,
                                                   const std::string& where) {
  std::vector<std::string> names;
  for (const auto& def : Definitions()) {
    if (def.info.name == name) {
      return def.make(ParamValues::Parse(def.info.params, raw, fmt::format("{} {}", where, name)));
    }
    names.push_back(def.info.name);
  }
  throw InputError(
      where, fmt::format("unknown noise generator '{}' (valid: {})", name, fmt::join(names, ", ")));
}

}  // namespace bb

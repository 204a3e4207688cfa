// Standard normal deviates in pairs, for the particle filter's inner loops.
#pragma once

#include <cmath>
#include <numbers>

#include "bb/core/random.h"

namespace bb::particle_internal {

// out[0..count) = iid N(0, 1): Box-Muller as in core's StandardNormal (uniforms from
// bb::Uniform, so the stream is the same with every standard library), but using both the cosine
// and the sine of each pair of uniforms, which halves the cost of a jitter or a ball sample.
inline void FillStandardNormals(Rng& rng, double* out, long count) {
  for (long i = 0; i < count; i += 2) {
    const double u1 = 1.0 - Uniform(rng, 0.0, 1.0);  // (0, 1]: the log is finite
    const double u2 = Uniform(rng, 0.0, 1.0);
    const double radius = std::sqrt(-2.0 * std::log(u1));
    const double angle = 2.0 * std::numbers::pi * u2;
    out[i] = radius * std::cos(angle);
    if (i + 1 < count) out[i + 1] = radius * std::sin(angle);
  }
}

}  // namespace bb::particle_internal

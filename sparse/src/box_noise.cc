#include "bb/sparse/box_noise.h"

#include <fmt/format.h>

#include "bb/core/error.h"
#include "bb/core/quote.h"

namespace bb {
namespace {

double RandomSign(Rng& rng) { return Uniform(rng, 0.0, 1.0) < 0.5 ? -1.0 : 1.0; }

}  // namespace

BoxNoiseKind ParseBoxNoise(const std::string& name, const std::string& where) {
  if (name == "uniform") return BoxNoiseKind::kUniform;
  if (name == "boundary") return BoxNoiseKind::kBoundary;
  if (name == "vertex") return BoxNoiseKind::kVertex;
  throw InputError(where, fmt::format("unknown noise {} for the sparse track (valid: uniform, "
                                      "boundary, vertex)",
                                      QuoteExcerpt(name)));
}

std::string ToString(BoxNoiseKind kind) {
  switch (kind) {
    case BoxNoiseKind::kUniform:
      return "uniform";
    case BoxNoiseKind::kBoundary:
      return "boundary";
    case BoxNoiseKind::kVertex:
      return "vertex";
  }
  return "uniform";
}

void SampleBoxNoise(BoxNoiseKind kind, const VecRef& half_widths, Rng& rng, Eigen::Ref<Vec> out) {
  const Eigen::Index n = half_widths.size();
  if (kind == BoxNoiseKind::kVertex) {
    for (Eigen::Index i = 0; i < n; ++i) out(i) = RandomSign(rng) * half_widths(i);
    return;
  }
  for (Eigen::Index i = 0; i < n; ++i) out(i) = Uniform(rng, -half_widths(i), half_widths(i));
  if (kind == BoxNoiseKind::kUniform) return;
  Eigen::Index active = 0;
  for (Eigen::Index i = 0; i < n; ++i) active += half_widths(i) > 0 ? 1 : 0;
  if (active == 0) return;
  auto pick = static_cast<Eigen::Index>(Uniform(rng, 0.0, static_cast<double>(active)));
  if (pick >= active) pick = active - 1;  // guards the (impossible in exact arithmetic) edge
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!(half_widths(i) > 0)) continue;
    if (pick-- == 0) {
      out(i) = RandomSign(rng) * half_widths(i);
      break;
    }
  }
}

void SampleInitialInBox(BoxNoiseKind kind, const VecRef& centre, const VecRef& half_widths,
                        Rng& rng, Eigen::Ref<Vec> out) {
  SampleBoxNoise(kind, half_widths, rng, out);
  out += centre;
}

}  // namespace bb

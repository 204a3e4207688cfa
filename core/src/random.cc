#include "bb/core/random.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <numbers>
#include <string_view>

namespace bb {
namespace {

std::uint64_t SplitMix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace

Rng MakeRng(std::uint64_t seed, std::initializer_list<std::uint64_t> stream_ids) {
  std::uint64_t state = SplitMix64(seed);
  for (std::uint64_t id : stream_ids) state = SplitMix64(state ^ SplitMix64(id + 1));
  // Seed all 312 words of the Mersenne twister from the mixed state (std::seed_seq on four words,
  // as MakeRng has always seeded its engines), so streams that differ in one id share no state
  // words.
  return Rng::FromSeedWords({static_cast<std::uint32_t>(state),
                             static_cast<std::uint32_t>(state >> 32),
                             static_cast<std::uint32_t>(SplitMix64(state)),
                             static_cast<std::uint32_t>(SplitMix64(state) >> 32)});
}

std::uint64_t StableHash(std::string_view text) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (unsigned char c : text) {
    hash ^= c;
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

namespace {

// Box-Muller on two uniforms; 1 - U is in (0, 1] so the log is finite.
struct NormalPair {
  double radius;
  double angle;
};

NormalPair DrawNormalPair(Rng& rng) {
  const double u1 = 1.0 - Uniform(rng, 0.0, 1.0);
  const double u2 = Uniform(rng, 0.0, 1.0);
  return {std::sqrt(-2.0 * std::log(u1)), 2.0 * std::numbers::pi * u2};
}

// Fills `out` with a standard normal vector whose direction is resolvable (squared norm at least
// 1e-300, redrawn otherwise: probability zero in practice) and returns its squared norm.
double FillNormalDirection(Rng& rng, Eigen::Ref<Vec> out) {
  double norm_sq = 0;
  do {
    FillStandardNormals(rng, out);
    norm_sq = out.squaredNorm();
  } while (norm_sq < 1e-300);
  return norm_sq;
}

}  // namespace

double StandardNormal(Rng& rng) {
  const NormalPair pair = DrawNormalPair(rng);
  return pair.radius * std::cos(pair.angle);
}

void FillStandardNormals(Rng& rng, Eigen::Ref<Vec> out) {
  const Eigen::Index count = out.size();
  for (Eigen::Index i = 0; i < count; i += 2) {
    const NormalPair pair = DrawNormalPair(rng);
    out(i) = pair.radius * std::cos(pair.angle);
    if (i + 1 < count) out(i + 1) = pair.radius * std::sin(pair.angle);
  }
}

void FillUniformOnSphere(Rng& rng, Eigen::Ref<Vec> out) {
  out /= std::sqrt(FillNormalDirection(rng, out));
}

void FillUniformInBall(Rng& rng, Eigen::Ref<Vec> out) {
  const double norm_sq = FillNormalDirection(rng, out);
  const double radius = std::pow(Uniform(rng, 0.0, 1.0), 1.0 / static_cast<double>(out.size()));
  out *= radius / std::sqrt(norm_sq);
}

Vec UniformOnSphere(Rng& rng, int n) {
  Vec v(n);
  double norm = 0;
  do {
    for (int i = 0; i < n; ++i) v(i) = StandardNormal(rng);
    norm = v.norm();
  } while (norm < 1e-300);
  return v / norm;
}

Vec UniformInBall(Rng& rng, int n) {
  const double radius = std::pow(Uniform(rng, 0.0, 1.0), 1.0 / n);
  return radius * UniformOnSphere(rng, n);
}

}  // namespace bb

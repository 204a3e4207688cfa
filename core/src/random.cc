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

// std::seed_seq on four words, as MakeRng has always seeded its engines: the algorithm the
// standard specifies ([rand.util.seedseq]), with the same output word for word, so every stream
// is unchanged. std::seed_seq takes four remainders modulo the output length per step (divisions
// the compiler cannot remove, the length being a run-time value) and keeps its words on the heap;
// this walks the indices with wrap-around increments instead, which makes a new stream ~20 %
// cheaper (the rest is the algorithm's serial dependency chain and the engine's first twist). A
// closed-loop episode opens several streams, so this is a visible part of a short episode.
class FourWordSeedSequence {
 public:
  using result_type = std::uint_least32_t;

  explicit FourWordSeedSequence(const std::array<std::uint32_t, 4>& words) : words_(words) {}

  static std::size_t size() { return 4; }

  void generate(std::uint_least32_t* begin, std::uint_least32_t* end) const {
    if (begin == end) return;
    const std::size_t n = static_cast<std::size_t>(end - begin);
    std::fill(begin, end, 0x8b8b8b8bu);
    const std::size_t s = size();
    const std::size_t t = (n >= 623)  ? 11
                          : (n >= 68) ? 7
                          : (n >= 39) ? 5
                          : (n >= 7)  ? 3
                                      : (n - 1) / 2;
    const std::size_t p = (n - t) / 2;
    const std::size_t q = p + t;
    const std::size_t m = std::max(s + 1, n);
    auto mix = [](std::uint32_t x) { return x ^ (x >> 27); };
    // k mod n, (k + p) mod n, (k + q) mod n and (k - 1) mod n, from k = 0 on.
    std::size_t kn = 0, kp = p % n, kq = q % n, km1 = n - 1;
    auto advance = [&] {
      for (std::size_t* i : {&kn, &kp, &kq, &km1}) {
        if (++*i == n) *i = 0;
      }
    };
    // Each step reads the word the previous step wrote last (index k - 1), so the whole loop is one
    // chain of dependent steps: that word is carried in a register rather than read back from
    // memory, which takes the store-to-load forwarding out of the chain. It is the word in memory
    // unless a step's other two writes (indices k + p, k + q) hit index k, which needs p or q to
    // be a multiple of n (never for the engines' lengths; then the word is read back).
    const bool carry = p % n != 0 && q % n != 0;
    std::uint32_t last = begin[km1];
    for (std::size_t k = 0; k < m; ++k) {
      const std::uint32_t r1 = 1664525u * mix(begin[kn] ^ begin[kp] ^ (carry ? last : begin[km1]));
      std::uint32_t r2 = r1;
      if (k == 0) {
        r2 += static_cast<std::uint32_t>(s);
      } else {
        r2 += static_cast<std::uint32_t>(kn);
        if (k <= s) r2 += words_[k - 1];
      }
      begin[kp] += r1;
      begin[kq] += r2;
      begin[kn] = r2;
      last = r2;
      advance();
    }
    for (std::size_t k = m; k < m + n; ++k) {
      const std::uint32_t r3 =
          1566083941u * mix(begin[kn] + begin[kp] + (carry ? last : begin[km1]));
      const std::uint32_t r4 = r3 - static_cast<std::uint32_t>(kn);
      begin[kp] ^= r3;
      begin[kq] ^= r4;
      begin[kn] = r4;
      last = r4;
      advance();
    }
  }

 private:
  std::array<std::uint32_t, 4> words_;
};

}  // namespace

Rng MakeRng(std::uint64_t seed, std::initializer_list<std::uint64_t> stream_ids) {
  std::uint64_t state = SplitMix64(seed);
  for (std::uint64_t id : stream_ids) state = SplitMix64(state ^ SplitMix64(id + 1));
  // Seed all 312 words of the Mersenne twister from the mixed state, so streams that differ in one
  // id share no state words.
  FourWordSeedSequence seq({static_cast<std::uint32_t>(state),
                            static_cast<std::uint32_t>(state >> 32),
                            static_cast<std::uint32_t>(SplitMix64(state)),
                            static_cast<std::uint32_t>(SplitMix64(state) >> 32)});
  return Rng(seq);
}

std::uint64_t StableHash(std::string_view text) {
  std::uint64_t hash = 0xcbf29ce484222325ULL;
  for (unsigned char c : text) {
    hash ^= c;
    hash *= 0x100000001b3ULL;
  }
  return hash;
}

// The distributions are written out rather than taken from <random>: the standard leaves their
// algorithms to the library, and results must be the same with every standard library.
double Uniform(Rng& rng, double lo, double hi) {
  // 53 random bits -> [0, 1).
  const double unit = static_cast<double>(rng() >> 11) * 0x1.0p-53;
  return lo + (hi - lo) * unit;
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

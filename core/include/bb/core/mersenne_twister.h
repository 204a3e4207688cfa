// The 64-bit Mersenne twister of every random stream (Rng, random.h): the engine
// std::mt19937_64 specifies ([rand.eng.mers], [rand.predef]), draw for draw and state for state,
// written out so that a stream is cheap to open and to run. libstdc++'s engine refills its 312
// words one at a time with a branch per word, ~4 ns a word, so refilling costs as much as the
// draws it serves in a short trial; this one refills with branch-free arithmetic the compiler
// vectorises. Every published figure depends on these streams: tests/core/random_test.cc checks
// the engine against std::mt19937_64 (seeding from an integer and from a seed sequence, draws
// across many refills, discard, equality).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

namespace bb {

class MersenneTwister64 {
 public:
  using result_type = std::uint64_t;

  static constexpr std::size_t kStateSize = 312;
  static constexpr std::uint64_t kDefaultSeed = 5489u;

  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return ~result_type{0}; }

  // std::mt19937_64() and std::mt19937_64(value).
  MersenneTwister64() { seed(kDefaultSeed); }
  explicit MersenneTwister64(result_type value) { seed(value); }
  // std::mt19937_64(q) for a seed sequence q (generate() of 2 * kStateSize 32-bit words).
  template <typename SeedSequence>
  explicit MersenneTwister64(SeedSequence& q) {
    seed(q);
  }

  // The engine std::mt19937_64(q) is for q = std::seed_seq{w0, w1, w2, w3} (MakeRng's streams),
  // seeded at its first use (a draw, discard or comparison) rather than here: seeding runs the
  // seed sequence's ~1250 dependent steps (~2.6 us), which a stream nothing draws from never pays.
  static MersenneTwister64 FromSeedWords(const std::array<std::uint32_t, 4>& words);
  // Seeds now the engines among `engines` that wait for their first use, their seed sequences run
  // interleaved: the steps of one depend on each other, those of different engines do not, so up
  // to four engines seed in about the time of one.
  static void SeedTogether(std::span<MersenneTwister64* const> engines);

  void seed(result_type value);
  template <typename SeedSequence>
  void seed(SeedSequence& q) {
    std::array<std::uint32_t, 2 * kStateSize> words;
    q.generate(words.data(), words.data() + words.size());
    SeedFromWords(words);
  }

  result_type operator()() {
    if (next_ >= kStateSize) Refill();
    result_type z = state_[next_++];
    z ^= (z >> 29) & 0x5555555555555555ULL;
    z ^= (z << 17) & 0x71d67fffeda60000ULL;
    z ^= (z << 37) & 0xfff7eee000000000ULL;
    z ^= z >> 43;
    return z;
  }

  // As many draws as `count`, without their values.
  void discard(unsigned long long count);

  // Equal states (the standard's equality), whether or not either is seeded yet.
  friend bool operator==(const MersenneTwister64& a, const MersenneTwister64& b);

 private:
  struct Unseeded {};
  explicit MersenneTwister64(Unseeded /*tag*/) {}

  // The state from a seed sequence's words, as the standard combines them (two words a state
  // word, the low one first; an all-zero state made nonzero).
  void SeedFromWords(const std::array<std::uint32_t, 2 * kStateSize>& words);
  // The deferred seeding of FromSeedWords, now.
  void SeedDeferred();
  // The next kStateSize words of the recurrence (after the deferred seeding, if any).
  void Refill();

  std::array<std::uint64_t, kStateSize> state_{};
  std::size_t next_ = kStateSize;
  // FromSeedWords' words while its seeding waits (next_ is then kStateSize, so the first draw
  // lands in Refill).
  std::array<std::uint32_t, 4> seed_words_{};
  bool seeding_deferred_ = false;
};

}  // namespace bb

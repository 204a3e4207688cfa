#include "bb/core/mersenne_twister.h"

namespace bb {
namespace {

// mt19937_64's parameters: w = 64, n = 312, m = 156, r = 31, a, f.
constexpr std::size_t kN = MersenneTwister64::kStateSize;
constexpr std::size_t kM = 156;
constexpr std::uint64_t kMatrixA = 0xb5026f5aa96619e9ULL;
constexpr std::uint64_t kUpperMask = ~std::uint64_t{0} << 31;
constexpr std::uint64_t kLowerMask = ~kUpperMask;
constexpr std::uint64_t kInitMultiplier = 6364136223846793005ULL;

// One word of the recurrence: the upper bit of `upper`, the lower 31 of `lower`, twisted into
// `far`. The standard's (y & 1) ? a : 0 as a mask, so that the loops below have no branch.
inline std::uint64_t Twisted(std::uint64_t upper, std::uint64_t lower, std::uint64_t far) {
  const std::uint64_t y = (upper & kUpperMask) | (lower & kLowerMask);
  return far ^ (y >> 1) ^ ((std::uint64_t{0} - (y & 1)) & kMatrixA);
}

// The output of std::seed_seq{w0, w1, w2, w3}.generate() into 2 * 312 words ([rand.util.seedseq]),
// word for word, for K sequences at once. std::seed_seq takes four remainders modulo the output
// length per step and keeps its words on the heap; this wraps the indices with a comparison.
// Each step reads the word the previous step wrote last (index k - 1), so a sequence
// is one chain of dependent steps: that word is carried in a register (it is the word in memory,
// the step's other two writes going to indices k + p and k + q, never k for this length), and the
// K chains, independent, run interleaved.
constexpr std::size_t kSeedWords = 2 * kN;

template <int K>
void GenerateSeedWords(const std::array<std::uint32_t, 4>* seeds,
                       std::array<std::uint32_t, kSeedWords>* out) {
  // The standard's n (the output length), s (the seed words), t, p and q.
  constexpr std::size_t kLength = kSeedWords;
  constexpr std::size_t kSeeds = 4;
  constexpr std::size_t kT = 11;  // n >= 623
  constexpr std::size_t kP = (kLength - kT) / 2;
  constexpr std::size_t kQ = kP + kT;
  static_assert(kP % kLength != 0 && kQ % kLength != 0, "the carried word would be overwritten");
  auto mix = [](std::uint32_t x) { return x ^ (x >> 27); };
  std::uint32_t* b[K];
  std::uint32_t last[K];
  for (int j = 0; j < K; ++j) {
    out[j].fill(0x8b8b8b8bu);
    b[j] = out[j].data();
    last[j] = b[j][kLength - 1];
  }
  // The first pass, k = 0 .. n - 1 (m = max(s + 1, n) = n), at indices k, k + p and k + q modulo
  // n; steps 1 .. s add the seed words, the rest run without a test.
  auto first = [&](std::size_t k, std::size_t kp, std::size_t kq, std::uint32_t add) {
    for (int j = 0; j < K; ++j) {
      const std::uint32_t r1 = 1664525u * mix(b[j][k] ^ b[j][kp] ^ last[j]);
      const std::uint32_t r2 = r1 + add + (k >= 1 && k <= kSeeds ? seeds[j][k - 1] : 0u);
      b[j][kp] += r1;
      b[j][kq] += r2;
      b[j][k] = r2;
      last[j] = r2;
    }
  };
  first(0, kP, kQ, static_cast<std::uint32_t>(kSeeds));
  for (std::size_t k = 1; k <= kSeeds; ++k) first(k, k + kP, k + kQ, static_cast<std::uint32_t>(k));
  for (std::size_t k = kSeeds + 1; k < kLength; ++k) {
    const std::size_t kp = k + kP < kLength ? k + kP : k + kP - kLength;
    const std::size_t kq = k + kQ < kLength ? k + kQ : k + kQ - kLength;
    for (int j = 0; j < K; ++j) {
      const std::uint32_t r1 = 1664525u * mix(b[j][k] ^ b[j][kp] ^ last[j]);
      const std::uint32_t r2 = r1 + static_cast<std::uint32_t>(k);
      b[j][kp] += r1;
      b[j][kq] += r2;
      b[j][k] = r2;
      last[j] = r2;
    }
  }
  // The second pass, k = n .. 2n - 1, at index k - n and its offsets.
  for (std::size_t i = 0; i < kLength; ++i) {
    const std::size_t kp = i + kP < kLength ? i + kP : i + kP - kLength;
    const std::size_t kq = i + kQ < kLength ? i + kQ : i + kQ - kLength;
    for (int j = 0; j < K; ++j) {
      const std::uint32_t r3 = 1566083941u * mix(b[j][i] + b[j][kp] + last[j]);
      const std::uint32_t r4 = r3 - static_cast<std::uint32_t>(i);
      b[j][kp] ^= r3;
      b[j][kq] ^= r4;
      b[j][i] = r4;
      last[j] = r4;
    }
  }
}

// Engines waiting for their seeding, up to four at a time.
constexpr int kSeedTogether = 4;

}  // namespace

MersenneTwister64 MersenneTwister64::FromSeedWords(const std::array<std::uint32_t, 4>& words) {
  MersenneTwister64 engine(Unseeded{});
  engine.seed_words_ = words;
  engine.seeding_deferred_ = true;
  return engine;
}

void MersenneTwister64::SeedDeferred() {
  std::array<std::uint32_t, kSeedWords> words;
  GenerateSeedWords<1>(&seed_words_, &words);
  SeedFromWords(words);
}

void MersenneTwister64::SeedTogether(std::span<MersenneTwister64* const> engines) {
  MersenneTwister64* batch[kSeedTogether];
  std::array<std::uint32_t, 4> seeds[kSeedTogether];
  std::array<std::uint32_t, kSeedWords> words[kSeedTogether];
  int count = 0;
  auto flush = [&] {
    switch (count) {
      case 1:
        GenerateSeedWords<1>(seeds, words);
        break;
      case 2:
        GenerateSeedWords<2>(seeds, words);
        break;
      case 3:
        GenerateSeedWords<3>(seeds, words);
        break;
      case 4:
        GenerateSeedWords<4>(seeds, words);
        break;
      default:
        break;
    }
    for (int j = 0; j < count; ++j) batch[j]->SeedFromWords(words[j]);
    count = 0;
  };
  for (MersenneTwister64* engine : engines) {
    if (!engine->seeding_deferred_) continue;
    batch[count] = engine;
    seeds[count] = engine->seed_words_;
    if (++count == kSeedTogether) flush();
  }
  flush();
}

bool operator==(const MersenneTwister64& a, const MersenneTwister64& b) {
  if (a.seeding_deferred_ || b.seeding_deferred_) {
    MersenneTwister64 seeded_a = a, seeded_b = b;
    if (seeded_a.seeding_deferred_) seeded_a.SeedDeferred();
    if (seeded_b.seeding_deferred_) seeded_b.SeedDeferred();
    return seeded_a == seeded_b;
  }
  return a.next_ == b.next_ && a.state_ == b.state_;
}

void MersenneTwister64::seed(result_type value) {
  seeding_deferred_ = false;
  state_[0] = value;
  for (std::size_t i = 1; i < kN; ++i) {
    const std::uint64_t previous = state_[i - 1];
    state_[i] = kInitMultiplier * (previous ^ (previous >> 62)) + i;
  }
  next_ = kN;
}

void MersenneTwister64::SeedFromWords(const std::array<std::uint32_t, 2 * kStateSize>& words) {
  seeding_deferred_ = false;
  bool zero = true;
  for (std::size_t i = 0; i < kN; ++i) {
    state_[i] = std::uint64_t{words[2 * i]} | (std::uint64_t{words[2 * i + 1]} << 32);
    // Only the upper w - r bits of the first word count (they alone enter the recurrence).
    if (zero && (i == 0 ? (state_[0] & kUpperMask) != 0 : state_[i] != 0)) zero = false;
  }
  if (zero) state_[0] = std::uint64_t{1} << 63;
  next_ = kN;
}

void MersenneTwister64::Refill() {
  if (seeding_deferred_) SeedDeferred();
  std::uint64_t* x = state_.data();
  // Each word depends on the next one's old value and on one kM away: the first loop reads words
  // not yet rewritten, the second words the first loop finished, so both vectorise.
  for (std::size_t k = 0; k < kN - kM; ++k) x[k] = Twisted(x[k], x[k + 1], x[k + kM]);
  for (std::size_t k = kN - kM; k < kN - 1; ++k) x[k] = Twisted(x[k], x[k + 1], x[k + kM - kN]);
  x[kN - 1] = Twisted(x[kN - 1], x[0], x[kM - 1]);
  next_ = 0;
}

void MersenneTwister64::discard(unsigned long long count) {
  if (seeding_deferred_) SeedDeferred();
  while (count > kN - next_) {
    count -= kN - next_;
    Refill();
  }
  next_ += static_cast<std::size_t>(count);
}

}  // namespace bb

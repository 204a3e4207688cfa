#include "bb/core/mersenne_twister.h"

namespace bb {
namespace {

// mt19937_64's parameters: w = 64, n = 312, m = 156, r = 31, a, f.
constexpr std::size_t kN = MersenneTwister64::state_size;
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

}  // namespace

void MersenneTwister64::seed(result_type value) {
  state_[0] = value;
  for (std::size_t i = 1; i < kN; ++i) {
    const std::uint64_t previous = state_[i - 1];
    state_[i] = kInitMultiplier * (previous ^ (previous >> 62)) + i;
  }
  next_ = kN;
}

void MersenneTwister64::SeedFromWords(const std::array<std::uint32_t, 2 * state_size>& words) {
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
  std::uint64_t* x = state_.data();
  // Each word depends on the next one's old value and on one kM away: the first loop reads words
  // not yet rewritten, the second words the first loop finished, so both vectorise.
  for (std::size_t k = 0; k < kN - kM; ++k) x[k] = Twisted(x[k], x[k + 1], x[k + kM]);
  for (std::size_t k = kN - kM; k < kN - 1; ++k) x[k] = Twisted(x[k], x[k + 1], x[k + kM - kN]);
  x[kN - 1] = Twisted(x[kN - 1], x[0], x[kM - 1]);
  next_ = 0;
}

void MersenneTwister64::discard(unsigned long long count) {
  while (count > kN - next_) {
    count -= kN - next_;
    Refill();
  }
  next_ += static_cast<std::size_t>(count);
}

}  // namespace bb

#include "bb/core/number_text.h"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <limits>
#include <system_error>

#include "bb/core/error.h"
#include "bb/core/quote.h"

namespace bb {
namespace {

bool EqualsLower(std::string_view text, std::string_view lower) {
  return text.size() == lower.size() &&
         std::equal(text.begin(), text.end(), lower.begin(), [](char a, char b) {
           return std::tolower(static_cast<unsigned char>(a)) == b;
         });
}

// The spellings of infinity and NaN that from_chars or YAML understand ("inf", ".NaN", "-.inf").
bool IsNonFiniteSpelling(std::string_view text) {
  if (!text.empty() && (text.front() == '+' || text.front() == '-')) text.remove_prefix(1);
  if (!text.empty() && text.front() == '.') text.remove_prefix(1);
  return EqualsLower(text, "inf") || EqualsLower(text, "infinity") || EqualsLower(text, "nan");
}

// from_chars takes '-' but not '+': drop one '+' that is followed by a digit or a '.'.
std::string_view WithoutPlus(std::string_view text) {
  if (text.size() >= 2 && text.front() == '+' &&
      (std::isdigit(static_cast<unsigned char>(text[1])) || text[1] == '.')) {
    text.remove_prefix(1);
  }
  return text;
}

// For a syntactically valid literal that from_chars reports out of range: whether its magnitude
// is too large (true) or too small (false). Its decimal order of magnitude is the exponent plus
// the position of the first nonzero digit relative to the point; an out-of-range literal is
// either above 1e308 or below 1e-323, so the sign of that order decides.
bool MagnitudeTooLarge(std::string_view digits) {
  if (!digits.empty() && digits.front() == '-') digits.remove_prefix(1);
  const std::size_t e = digits.find_first_of("eE");
  const std::string_view mantissa = digits.substr(0, e);
  long long exponent = 0;
  if (e != std::string_view::npos) {
    std::string_view exp_text = digits.substr(e + 1);
    if (!exp_text.empty() && exp_text.front() == '+') exp_text.remove_prefix(1);
    const auto [ptr, ec] =
        std::from_chars(exp_text.data(), exp_text.data() + exp_text.size(), exponent);
    if (ec == std::errc::result_out_of_range) return exp_text.front() != '-';
  }
  const std::size_t point = std::min(mantissa.find('.'), mantissa.size());
  const std::size_t first = mantissa.find_first_of("123456789");
  // Position of the first nonzero digit: 1 for "1.0" (order 0 means 1 <= v < 10, counted as 1).
  const long long position = first < point ? static_cast<long long>(point - first)
                                           : -static_cast<long long>(first - point) + 1;
  return exponent + position > 0;
}

}  // namespace

double ParseDouble(std::string_view text, const std::string& where) {
  if (text.empty()) throw InputError(where, "empty (a number is required)");
  if (IsNonFiniteSpelling(text)) {
    throw InputError(where, fmt::format("{} is not a finite number", QuoteExcerpt(text)));
  }
  const std::string_view digits = WithoutPlus(text);
  double value = 0;
  const char* end = digits.data() + digits.size();
  const auto [ptr, ec] = std::from_chars(digits.data(), end, value, std::chars_format::general);
  if (ptr != end || (ec != std::errc() && ec != std::errc::result_out_of_range)) {
    throw InputError(where, fmt::format("{} is not a number", QuoteExcerpt(text)));
  }
  if (ec == std::errc::result_out_of_range) {
    throw InputError(
        where, MagnitudeTooLarge(digits)
                   ? fmt::format("{} is too large for a double (above {:.4g})", QuoteExcerpt(text),
                                 std::numeric_limits<double>::max())
                   : fmt::format("{} is too close to zero for a double (nonzero "
                                 "but below {:.2g}, the smallest subnormal)",
                                 QuoteExcerpt(text), std::numeric_limits<double>::denorm_min()));
  }
  // Not reachable after the spelling check (from_chars only makes non-finite values from those
  // spellings); kept so that no future spelling lets one through.
  if (!std::isfinite(value)) {
    throw InputError(where, fmt::format("{} is not a finite number", QuoteExcerpt(text)));
  }
  return value;
}

double ParseDouble(std::string_view text, double min, double max, const std::string& where) {
  const double value = ParseDouble(text, where);
  if (!(value >= min && value <= max)) {
    throw InputError(where, fmt::format("{} is outside [{}, {}]", QuoteExcerpt(text), min, max));
  }
  return value;
}

std::int64_t ParseInteger(std::string_view text, std::int64_t min, std::int64_t max,
                          const std::string& where) {
  if (text.empty()) throw InputError(where, "empty (a whole number is required)");
  const std::string_view digits = WithoutPlus(text);
  const bool well_formed =
      !digits.empty() &&
      std::all_of(digits.begin() + (digits.front() == '-' ? 1 : 0), digits.end(),
                  [](char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }) &&
      digits != "-";
  if (!well_formed) {
    throw InputError(where, fmt::format("{} is not a whole number", QuoteExcerpt(text)));
  }
  std::int64_t value = 0;
  const auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
  // Only digits here, so the one possible failure is a value beyond 64 bits: out of any range.
  if (ec != std::errc() || value < min || value > max) {
    throw InputError(where, fmt::format("{} is outside [{}, {}]", QuoteExcerpt(text), min, max));
  }
  return value;
}

std::uint64_t ParseSeed(std::string_view text, const std::string& where) {
  return static_cast<std::uint64_t>(
      ParseInteger(text, 0, static_cast<std::int64_t>(kMaxSeed), where));
}

}  // namespace bb

// The one parser of numbers written as text (parameters, YAML values, CSV cells, command-line
// options, seeds). Every reader of the project calls it, so every number is accepted or rejected
// by the same rules with the same messages (docs/file-formats.md, "Numbers"):
//
// - optional sign ('+' or '-'), decimal digits with an optional fraction ("2", "-0.5", ".5",
//   "1."), optional exponent ("1e-3", "2E+4"); no blanks, no hexadecimal, no digit separators;
// - a value must be finite: "inf", "infinity", "nan" (any case, with or without YAML's leading
//   '.') are refused as "not a finite number";
// - subnormal values (magnitudes from 4.9e-324 to 2.2e-308) are accepted, rounded to the nearest
//   double, like every other finite value; a nonzero value that rounds to 0 ("1e-400") and a value
//   beyond the largest double ("1e400") are refused, each with its own message;
// - a whole number is digits with an optional sign only ("3.0" and "1e3" are refused), and must lie
//   in the range its caller asks for (a value beyond 64 bits is reported as out of that range).
//
// Every failure throws InputError(where, what): `where` names the parameter, field or row
// ("--param eta", "suite.yaml:3:7: seed", "d.csv:10: y0"), `what` quotes a short excerpt of the
// text (QuoteExcerpt).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

namespace bb {

// The one seed range of the project: suites, `--seed` options and seed parameters accept
// [0, kMaxSeed]. 2^53 - 1 is the largest integer a double (and so a ParamSpec range and a JSON
// number read by any JSON library) holds exactly, so a seed survives every report unchanged.
inline constexpr std::uint64_t kMaxSeed = (std::uint64_t{1} << 53) - 1;

// A finite double.
double ParseDouble(std::string_view text, const std::string& where);
// A finite double in [min, max] ("'2' is outside [0, 1]").
double ParseDouble(std::string_view text, double min, double max, const std::string& where);
// A whole number in [min, max].
std::int64_t ParseInteger(std::string_view text, std::int64_t min, std::int64_t max,
                          const std::string& where);
// A seed: a whole number in [0, kMaxSeed].
std::uint64_t ParseSeed(std::string_view text, const std::string& where);

}  // namespace bb

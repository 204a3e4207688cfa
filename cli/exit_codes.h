// The exit statuses of beliefbench (documented in `beliefbench --help` and the README).
#pragma once

namespace bb::cli {

inline constexpr int kExitOk = 0;
// An unexpected exception (a bug, or an unforeseen failure such as running out of memory).
inline constexpr int kExitInternalError = 1;
// Bad input or usage: a file, key, row, parameter or option; nothing was written.
inline constexpr int kExitBadInput = 2;
// `run` completed and wrote its results, but at least one cell failed (its error is in the table,
// results.json and summary.csv).
inline constexpr int kExitCellsFailed = 3;
// `falsify` found a counterexample: the set of an estimator that declares a guarantee missed the
// true state (written to --out when given). The same status as kExitCellsFailed: the command ran
// to the end, and what it checked failed.
inline constexpr int kExitGuaranteeBroken = 3;

}  // namespace bb::cli

// Checked conversions of the keyword arguments that are not arrays: whole numbers (horizons,
// budgets, seeds, episodes) by the project's one number parser, so a bad value gets the command
// line's message ("horizon: '0' is outside [1, 100000]"), file paths, and dicts of parameters.
#pragma once

#include <pybind11/pybind11.h>

#include <cstdint>
#include <string>

#include "bb/core/params.h"

namespace bb::python {

// An int (or anything with __index__, numpy integers included) in [min, max]. ValueError
// "<where>: ..." otherwise: a float or a bool with the parser's "'1.5' is not a whole number".
std::int64_t WholeNumber(const pybind11::handle& value, std::int64_t min, std::int64_t max,
                         const std::string& where);

// A seed in [0, kMaxSeed], the project's one seed range.
std::uint64_t SeedNumber(const pybind11::handle& value, const std::string& where);

// A file path: a str or an os.PathLike (pathlib.Path), through os.fspath. ValueError "<where>:
// expected a path, got <type>" otherwise.
std::string PathText(const pybind11::handle& value, const std::string& where);

// None (no parameters) or a dict of scalar parameter values, as their texts; `where` prefixes
// the messages about a value ("task.noise uniform: scale").
RawParams ParamsFromDict(const pybind11::handle& value, const std::string& argument,
                         const std::string& where);

}  // namespace bb::python
